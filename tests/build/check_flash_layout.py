#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""check_flash_layout.py <readelf> <image-base>: the parameter sectors are empty.

The board's flash sectors 1 and 2 (0x08004000 .. 0x0800C000) hold the
parameter store (firmware/board/stm32f405/fja_board_params.h) and must never
receive code or data from an image: no allocated section and no loaded
segment byte of <image-base>.elf lies there, no data record of
<image-base>.hex does, and <image-base>.bin reads 0xFF (erased) there.  Also:
the vector table is at 0x08000000 and the code starts at sector 3.
Prints one line per image file; exits 1 on the first violation.
"""
import subprocess
import sys

LO, HI = 0x08004000, 0x0800C000
FLASH0, SECTOR3 = 0x08000000, 0x0800C000


def fail(msg):
    print(f"FAIL: {msg}", file=sys.stderr)
    sys.exit(1)


def overlaps(a, n):
    return n > 0 and a < HI and a + n > LO


def check_elf(readelf, elf):
    out = subprocess.run([readelf, "-SW", elf], check=True, capture_output=True,
                         text=True).stdout
    vec = text = None
    for line in out.splitlines():
        parts = line.replace("[ ", "[").split()
        if len(parts) < 7 or not parts[0].startswith("["):
            continue
        name, typ, addr, _off, size, flags = parts[1], parts[2], parts[3], parts[4], parts[5], parts[7] if len(parts) > 7 else ""
        try:
            a, n = int(addr, 16), int(size, 16)
        except ValueError:
            continue
        if "A" in flags and overlaps(a, n):
            fail(f"{elf}: section {name} at 0x{a:08X} (+{n}) is in the parameter sectors")
        if name == ".isr_vector":
            vec = a
        if name == ".text":
            text = a
    if vec != FLASH0:
        fail(f"{elf}: .isr_vector at {vec!r}, not 0x{FLASH0:08X}")
    if text is None or text < SECTOR3:
        fail(f"{elf}: .text at {text!r}, below sector 3 (0x{SECTOR3:08X})")
    out = subprocess.run([readelf, "-lW", elf], check=True, capture_output=True,
                         text=True).stdout
    loads = 0
    for line in out.splitlines():
        parts = line.split()
        if parts and parts[0] == "LOAD":
            paddr, filesz = int(parts[3], 16), int(parts[4], 16)
            loads += 1
            if overlaps(paddr, filesz):
                fail(f"{elf}: a LOAD segment at 0x{paddr:08X} (+{filesz}) is in the "
                     "parameter sectors")
    print(f"{elf}: {loads} LOAD segments, none in 0x{LO:08X}..0x{HI:08X}; vectors at "
          f"0x{vec:08X}, .text at 0x{text:08X}")


def check_hex(path):
    base = 0
    records = 0
    with open(path) as f:
        for line in f:
            line = line.strip()
            if not line.startswith(":"):
                continue
            raw = bytes.fromhex(line[1:])
            if sum(raw) & 0xFF:
                fail(f"{path}: bad checksum in {line}")
            n, addr, typ = raw[0], (raw[1] << 8) | raw[2], raw[3]
            if typ == 0x04:
                base = ((raw[4] << 8) | raw[5]) << 16
            elif typ == 0x02:
                base = ((raw[4] << 8) | raw[5]) << 4
            elif typ == 0x00:
                records += 1
                if overlaps(base + addr, n):
                    fail(f"{path}: data at 0x{base + addr:08X} in the parameter sectors")
    print(f"{path}: {records} data records, none in the parameter sectors")


def check_bin(path):
    with open(path, "rb") as f:
        data = f.read()
    if len(data) <= HI - FLASH0:
        fail(f"{path}: {len(data)} bytes, does not reach sector 3")
    gap = data[LO - FLASH0:HI - FLASH0]
    if gap != b"\xff" * len(gap):
        fail(f"{path}: the parameter sectors are not 0xFF in the binary")
    print(f"{path}: {len(data)} bytes, 0x{LO - FLASH0:X}..0x{HI - FLASH0:X} all 0xFF")


def main():
    if len(sys.argv) != 3:
        fail("usage: check_flash_layout.py <readelf> <image-base>")
    readelf, base = sys.argv[1], sys.argv[2]
    check_elf(readelf, base + ".elf")
    check_hex(base + ".hex")
    check_bin(base + ".bin")


if __name__ == "__main__":
    main()
