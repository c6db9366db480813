#!/usr/bin/env python3
"""Check the frame table of docs/can-protocol.md against the C headers.

usage: check_frame_table.py CAN-PROTOCOL.md DBC_FRAMES_EXE APP_DIR

The function codes are the C enums (FJA_CAN_FN_* in fja_can_proto.h and
fja_can_version.h, FJA_DL_FN_* in fja_drive_link.h, under APP_DIR); the
lengths are those the C encoders write (DBC_FRAMES_EXE, node 1).  The
document's table must list every function once, with the C name (the
drive link's without its FJA_DL_FN_ prefix), the identifier
function * 0x40 + n and the encoders' DLC, and nothing else; the codes it
calls unassigned, and those the headers call unassigned, must be assigned
to nothing.  Exit 0, or 1 with a list.
"""
import os
import re
import subprocess
import sys

ENUM = re.compile(r'\b(FJA_CAN_FN|FJA_DL_FN)_(\w+)\s*=\s*(0x[0-9A-Fa-f]+|\d+)')
ROW = re.compile(r'^\|\s*(0x[0-9A-Fa-f]{2})\s*\|\s*(0x[0-9A-Fa-f]{3})\s*\+\s*n\s*\|([^|]*)\|'
                 r'\s*(\d+)\s*\|\s*(\w+)\s*\|')
UNASSIGNED = re.compile(r'[Ff]unction\s+codes\s+(.*?)\s+are\s+unassigned', re.S)
CODE = re.compile(r'(0x[0-9A-Fa-f]{2})(?:\s*\.\.\s*(0x[0-9A-Fa-f]{2}))?')
HEADERS = ("fja_can_proto.h", "fja_can_version.h", "fja_drive_link.h")


def c_functions(app_dir):
    fns = {}
    for h in HEADERS:
        with open(os.path.join(app_dir, h), encoding="utf-8") as fh:
            for prefix, name, code in ENUM.findall(fh.read()):
                fns[int(code, 0)] = name
    return fns


def unassigned(text):
    codes = set()
    for m in UNASSIGNED.finditer(text):
        # The sentence may be broken over comment lines: drop " * " prefixes;
        # its last clause (after a ';') names the free codes; a parenthesis
        # explains one.
        phrase = re.sub(r'\n\s*\*?', ' ', m.group(1)).split(";")[-1]
        phrase = re.sub(r'\([^)]*\)', '', phrase)
        for a, b in CODE.findall(phrase):
            lo = int(a, 16)
            codes.update(range(lo, int(b, 16) + 1) if b else [lo])
    return codes


def main():
    doc_path, exe, app_dir = sys.argv[1:4]
    fns = c_functions(app_dir)
    out = subprocess.run([exe], check=True, capture_output=True, text=True).stdout
    dlc = {}
    for line in out.splitlines():
        name, ident, length = line.split()[:3]
        dlc[int(ident, 16) >> 6] = int(length)
    with open(doc_path, encoding="utf-8") as fh:
        doc = fh.read()
    errors, rows = [], {}
    for line in doc.splitlines():
        m = ROW.match(line)
        if not m:
            continue
        fn, base, _, length, name = m.groups()
        code = int(fn, 16)
        if code in rows:
            errors.append(f"{fn}: listed twice")
        rows[code] = name
        if code not in fns:
            errors.append(f"{fn} {name}: in the document, not a function of the C headers")
            continue
        if name != fns[code]:
            errors.append(f"{fn}: the document names it {name}, the C headers {fns[code]}")
        if int(base, 16) != code << 6:
            errors.append(f"{fn} {name}: id {base} + n, the function gives 0x{code << 6:03X} + n")
        if code not in dlc:
            errors.append(f"{fn} {name}: no encoder of dbc_frames makes it")
        elif int(length) != dlc[code]:
            errors.append(f"{fn} {name}: DLC {length} in the document, {dlc[code]} encoded")
        else:
            print(f"ok {fn} {name} DLC {length}")
    for code in sorted(set(fns) - set(rows)):
        errors.append(f"0x{code:02X} {fns[code]}: a C function the document's table lacks")
    free_doc = unassigned(doc)
    if not free_doc:
        errors.append("the document does not say which function codes are unassigned")
    for where, free in (("the document", free_doc),
                        ("fja_can_proto.h", unassigned(open(os.path.join(app_dir, HEADERS[0]),
                                                            encoding="utf-8").read()))):
        for code in sorted(free & set(fns)):
            errors.append(f"{where} calls 0x{code:02X} unassigned; it is {fns[code]}")
    for code in sorted(set(range(0x20)) - set(fns) - free_doc):
        errors.append(f"0x{code:02X}: neither assigned nor listed as unassigned in the document")
    for e in errors:
        print("FAIL:", e)
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
