#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Check the frame table of docs/can-protocol.md against the C headers.

usage: check_frame_table.py CAN-PROTOCOL.md DBC_FRAMES_EXE SOURCE_DIR

The function codes are the C enums (FJA_CAN_FN_* in fja_can_proto.h and
fja_can_version.h, FJA_DL_FN_* in hal/drive/fja_drive_link.h); the
lengths are those the C encoders write (DBC_FRAMES_EXE, node 1).  The
document's table must list every function once, with the C name (the
drive link's without its FJA_DL_FN_ prefix), the 29-bit identifier
prefix + function * 0x40 + n (the prefix FJA_CAN_CMD_PREFIX, or
FJA_DL_PREFIX for the drive link's functions), the identifier the encoders
write (node 1, extended) and their DLC, and nothing else; the codes it
calls unassigned, and those the headers call unassigned, must be assigned
to nothing.  The FAULT events table names every cause the C code sends
(code and name), and the ERROR row lists exactly the reasons a joint
sends (both from DBC_FRAMES_EXE --values).  The Parameters section's
"Indices 0..N" and "FJA_PARAMS_COUNT = M" and its examples (index and
`name`) agree with the record (DBC_FRAMES_EXE --params).  Exit 0, or 1
with a list.
"""
import os
import re
import subprocess
import sys

ENUM = re.compile(r'\b(FJA_CAN_FN|FJA_DL_FN)_(\w+)\s*=\s*(0x[0-9A-Fa-f]+|\d+)')
ROW = re.compile(r'^\|\s*(0x[0-9A-Fa-f]{2})\s*\|\s*(0x[0-9A-Fa-f]{8})\s*\+\s*n\s*\|([^|]*)\|'
                 r'\s*(\d+)\s*\|\s*(\w+)\s*\|')
PREFIX = re.compile(r'#define\s+(FJA_CAN_CMD_PREFIX|FJA_DL_PREFIX)\s+(0x[0-9A-Fa-f]+)u')
UNASSIGNED = re.compile(r'[Ff]unction\s+codes\s+(.*?)\s+are\s+unassigned', re.S)
CODE = re.compile(r'(0x[0-9A-Fa-f]{2})(?:\s*\.\.\s*(0x[0-9A-Fa-f]{2}))?')
# Relative to the source tree.
HEADERS = ("firmware/app/fja_can_proto.h", "firmware/app/fja_can_version.h",
           "hal/drive/fja_drive_link.h")
FAULT_ROW = re.compile(r'^\|\s*(\d+)\s*\|\s*([A-Z_]+):')
REASONS = re.compile(r'\[0\] reason \(([^;]*?)\);')
PARAM_RANGE = re.compile(r'Indices\s+0\.\.(\d+)\s+are\s+the\s+record\'s\s+parameters\s+'
                         r'\(FJA_PARAMS_COUNT\s+=\s+(\d+),(.*?)\)', re.S)
PARAM_EXAMPLE = re.compile(r'(\d+)\s+`([\w.]+)`')


def c_functions(src_dir):
    """{code: name}, {code: identifier prefix}, from the headers."""
    fns, prefixes, defs = {}, {}, {}
    for h in HEADERS:
        with open(os.path.join(src_dir, h), encoding="utf-8") as fh:
            text = fh.read()
        defs.update({k: int(v, 16) for k, v in PREFIX.findall(text)})
        for kind, name, code in ENUM.findall(text):
            fns[int(code, 0)] = name
            prefixes[int(code, 0)] = kind
    key = {"FJA_CAN_FN": "FJA_CAN_CMD_PREFIX", "FJA_DL_FN": "FJA_DL_PREFIX"}
    return fns, {c: defs[key[k]] for c, k in prefixes.items()}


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


def check_values(doc, exe):
    """The FAULT cause table and the ERROR row's reasons against the C code."""
    out = subprocess.run([exe, "--values"], check=True, capture_output=True, text=True).stdout
    faults, reasons = {}, set()
    for line in out.splitlines():
        f = line.split()
        if f[:3] == ["VAL", "FAULT", "code"]:
            faults[int(f[3])] = f[4]
        elif f[:3] == ["VAL", "ERROR", "reason"]:
            reasons.add(int(f[3]))
    errors = []
    section = doc.split("## FAULT events", 1)
    rows = {}
    if len(section) == 2:
        for line in section[1].split("\n## ", 1)[0].splitlines():
            m = FAULT_ROW.match(line)
            if m:
                rows[int(m.group(1))] = m.group(2)
    if rows != faults:
        errors.append(f"FAULT events table {rows}, C causes {faults}")
    else:
        print(f"ok FAULT causes 1..{max(faults)}")
    m = REASONS.search(doc)
    listed = {int(n) for n in re.findall(r'(?<![0-9x])(\d+) [a-zA-Z]', m.group(1))} if m else set()
    if listed != reasons:
        errors.append(f"ERROR row lists reasons {sorted(listed)}, the C code sends {sorted(reasons)}")
    else:
        print(f"ok ERROR reasons {sorted(reasons)}")
    return errors


def check_params(doc, exe):
    """The prose of the Parameters section against the record's table."""
    out = subprocess.run([exe, "--params"], check=True, capture_output=True, text=True).stdout
    lines = out.splitlines()
    count = int(lines[0].split()[1])
    names = {}
    for line in lines[1:]:
        f = line.split()
        names[int(f[1])] = f[2]
    m = PARAM_RANGE.search(doc)
    if not m:
        return ["the document does not say \"Indices 0..N are the record's parameters "
                "(FJA_PARAMS_COUNT = M, ...)\""]
    errors = []
    last, said = int(m.group(1)), int(m.group(2))
    if last != count - 1 or said != count:
        errors.append(f"parameters: the document says indices 0..{last}, FJA_PARAMS_COUNT = "
                      f"{said}; the record has {count} (0..{count - 1})")
    examples = PARAM_EXAMPLE.findall(m.group(3))
    if not examples:
        errors.append("parameters: the document gives no example (index `name`)")
    for index, name in examples:
        if names.get(int(index)) != name:
            errors.append(f"parameters: the document gives {index} `{name}`, the record "
                          f"{index} `{names.get(int(index))}`")
    if not errors:
        print(f"ok parameters 0..{count - 1}, FJA_PARAMS_COUNT {count}, "
              + ", ".join(f"{i} {n}" for i, n in examples))
    return errors


def main():
    doc_path, exe, src_dir = sys.argv[1:4]
    fns, prefix = c_functions(src_dir)
    out = subprocess.run([exe], check=True, capture_output=True, text=True).stdout
    dlc, ids = {}, {}
    for line in out.splitlines():
        name, ident, length = line.split()[:3]
        code = (int(ident, 16) >> 6) & 0x1F
        dlc[code] = int(length)
        ids[code] = int(ident, 16)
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
        want = prefix[code] | code << 6
        if int(base, 16) != want:
            errors.append(f"{fn} {name}: id {base} + n, the header gives 0x{want:08X} + n")
        if code in ids and ids[code] != want | 1:
            errors.append(f"{fn} {name}: the encoder writes 0x{ids[code]:08X} for node 1")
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
                        ("fja_can_proto.h", unassigned(open(os.path.join(src_dir, HEADERS[0]),
                                                            encoding="utf-8").read()))):
        for code in sorted(free & set(fns)):
            errors.append(f"{where} calls 0x{code:02X} unassigned; it is {fns[code]}")
    for code in sorted(set(range(0x20)) - set(fns) - free_doc):
        errors.append(f"0x{code:02X}: neither assigned nor listed as unassigned in the document")
    errors += check_values(doc, exe)
    errors += check_params(doc, exe)
    for e in errors:
        print("FAIL:", e)
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
