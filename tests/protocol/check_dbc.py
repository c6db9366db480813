#!/usr/bin/env python3
"""Check docs/fja.dbc against the C encoders (tests/protocol/dbc_frames.c).

usage: check_dbc.py FJA.dbc DBC_FRAMES_EXE

For every frame the C program encodes: the DBC has a message of that name
with the same identifier and DLC, and decoding the bytes with the DBC's
signals (start bit, length, byte order, sign, scale, offset, float type)
gives the field values the C program put in, to half a scale step.  And the
DBC has no message the C program does not make.  Exit 0 or 1 with a list.
"""
import re
import struct
import subprocess
import sys

SG = re.compile(r'^\s*SG_\s+(\w+)\s*:\s*(\d+)\|(\d+)@([01])([+-])\s*\(([^,]+),([^)]+)\)')
BO = re.compile(r'^BO_\s+(\d+)\s+(\w+)\s*:\s*(\d+)\s+\w+')
VT = re.compile(r'^SIG_VALTYPE_\s+(\d+)\s+(\w+)\s*:\s*([12])\s*;')


def parse(path):
    msgs, cur, floats = {}, None, set()
    for line in open(path, encoding="ascii"):
        m = BO.match(line)
        if m:
            cur = {"id": int(m.group(1)), "dlc": int(m.group(3)), "signals": {}}
            msgs[m.group(2)] = cur
            continue
        m = SG.match(line)
        if m and cur is not None:
            name, start, length, order, sign, scale, offset = m.groups()
            if order != "1":
                raise SystemExit(f"{name}: only little-endian (@1) signals are used")
            cur["signals"][name] = (int(start), int(length), sign == "-", float(scale),
                                    float(offset))
            continue
        m = VT.match(line)
        if m:
            floats.add((int(m.group(1)), m.group(2)))
    return msgs, floats


def decode(data, sig, is_float):
    start, length, signed, scale, offset = sig
    raw = int.from_bytes(data, "little") >> start & ((1 << length) - 1)
    if is_float:
        return struct.unpack("<f", raw.to_bytes(4, "little"))[0] * scale + offset
    if signed and raw >> (length - 1):
        raw -= 1 << length
    return raw * scale + offset


def main():
    msgs, floats = parse(sys.argv[1])
    out = subprocess.run([sys.argv[2]], check=True, capture_output=True, text=True).stdout
    errors, seen = [], set()
    for line in out.splitlines():
        name, ident, dlc, hexdata, *fields = line.split()
        seen.add(name)
        data = b"" if hexdata == "-" else bytes.fromhex(hexdata)
        msg = msgs.get(name)
        if msg is None:
            errors.append(f"{name}: not in the DBC")
            continue
        if msg["id"] != int(ident, 16) or msg["dlc"] != int(dlc):
            errors.append(f"{name}: DBC id 0x{msg['id']:03X} DLC {msg['dlc']}, C 0x{ident} DLC {dlc}")
        want = dict(f.split("=") for f in fields)
        if set(want) != set(msg["signals"]):
            errors.append(f"{name}: DBC signals {sorted(msg['signals'])}, C fields {sorted(want)}")
            continue
        for sig, value in want.items():
            s = msg["signals"][sig]
            got = decode(data.ljust(8, b"\0"), s, (msg["id"], sig) in floats)
            tol = s[3] / 2 if (msg["id"], sig) not in floats else 1e-6 * max(1.0, abs(float(value)))
            if abs(got - float(value)) > tol:
                errors.append(f"{name}.{sig}: DBC decodes {got}, C encoded {value}")
        print(f"ok {name} 0x{int(ident, 16):03X} DLC {dlc}: {' '.join(fields)}")
    for name in sorted(set(msgs) - seen):
        errors.append(f"{name}: in the DBC but not a frame of the C protocol")
    for e in errors:
        print("FAIL:", e)
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
