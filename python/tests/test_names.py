# SPDX-License-Identifier: Apache-2.0
"""The enumerations of fja.protocol against the C headers they name.

Every member must be the C enumerator of the same name and value, and every
C enumerator must have its member (so a cause added in C fails here until
Python names it).  Where docs/fja.dbc has VAL_ tables, they must give the
same set of values.
"""
import os
import re

import pytest

from conftest import REPO
from fja import protocol as P


def c_xlist(path, macro, prefix="", negate=False):
    """The rows X(NAME, value, ...) of an X-macro table, as {NAME without prefix: value}."""
    text = open(os.path.join(REPO, path), encoding="ascii").read()
    body = text[text.index("#define " + macro + "(X)"):]
    body = body[:body.index("\n\n")]
    out = {}
    for name, value in re.findall(r"\bX\((\w+),\s*(-?\d+)", body):
        v = int(value)
        out[name[len(prefix):] if name.startswith(prefix) else name] = -v if negate else v
    assert out, f"no rows of {macro} in {path}"
    return out


def c_enum(path, prefix, negate=False, shift=False):
    text = open(os.path.join(REPO, path), encoding="ascii").read()
    if shift:
        pat = rf"\b{prefix}(\w+)\s*=\s*1u\s*<<\s*(\d+)"
    else:
        pat = rf"\b{prefix}(\w+)\s*=\s*(-?\s*\d+)"
    out = {}
    for name, value in re.findall(pat, text):
        if name.endswith("_") or name in ("NONE",):
            continue
        v = int(value.replace(" ", ""))
        out[name] = (1 << v) if shift else (-v if negate else v)
    assert out, f"no {prefix}* in {path}"
    return out


CASES = [
    (P.Mode, "firmware/control/fja_ctrl.h", "FJA_MODE_", {}),
    (P.Structure, "firmware/control/fja_ctrl.h", "FJA_STRUCT_", {}),
    (P.IdentKind, "firmware/control/fja_ident.h", "FJA_IDENT_", {}),
    (P.CalState, "firmware/app/fja_cal.h", "FJA_CAL_", {}),
    (P.ParamOp, "firmware/app/fja_can_proto.h", "FJA_CAN_PARAM_OP_", {}),
]


@pytest.mark.parametrize("enum_cls,path,prefix,_", CASES, ids=[c[0].__name__ for c in CASES])
def test_enum_matches_c(enum_cls, path, prefix, _):
    c = c_enum(path, prefix)
    if enum_cls is P.IdentKind:
        c = {k: v for k, v in c.items() if k in ("PRBS", "CHIRP")}
    if enum_cls is P.CalState:
        c = {k: v for k, v in c.items() if not k.startswith("HARMONIC") and k.isupper()
             and v < 16}
    assert {m.name: m.value for m in enum_cls} == c


def test_fault_causes_are_the_fault_table():
    c = c_xlist("firmware/common/fja_fault.h", "FJA_FAULT_LIST")
    assert {m.name: m.value for m in P.FaultCause} == c


def test_drive_fault_values_are_decoded_as_fja_can_does():
    t = P.fault_value_text
    assert t(P.FaultCause.DRIVE_EMCY, float(0x231081)) == "EMCY 0x2310, error register 0x81"
    assert t(P.FaultCause.DRIVE_HEARTBEAT, -1.0) == "no heartbeat"
    assert t(P.FaultCause.DRIVE_HEARTBEAT, 4.0) == "NMT state 4"
    assert t(P.FaultCause.DRIVE_STATE, float(0x0218)) == "statusword 0x0218"
    assert t(P.FaultCause.DRIVE_PDO, float(0x11)) == "TPDO1 missing"
    assert t(P.FaultCause.DRIVE_PDO, float(0x612)) == "TPDO1 length 6"
    assert t(P.FaultCause.DRIVE_EMCY, 1.5) == ""
    assert t(P.FaultCause.WATCHDOG, 100.0) == ""
    from fja.errors import JointFault
    assert "EMCY 0x2310, error register 0x81" in str(JointFault(1, 20, 5, float(0x231081)))
    assert "value 100 ticks" in str(JointFault(1, 6, 5, 100.0))


def test_can_errors_are_the_negated_reasons():
    c = c_xlist("firmware/app/fja_can_proto.h", "FJA_CAN_REASON_LIST", negate=True)
    assert {m.name: m.value for m in P.CanError} == c


def test_app_errors_are_the_common_and_params_codes_of_fja_err_t():
    text = open(os.path.join(REPO, "firmware/common/fja_err.h"), encoding="ascii").read()
    rows = re.findall(r"\bX\((FJA_\w+),\s*(-?\d+),\s*(\w+),", text)
    c = {name[len("FJA_ERR_"):] if name != "FJA_OK" else "OK": int(v)
         for name, v, layer in rows if layer in ("OK", "COMMON", "PARAMS")}
    assert len(c) >= 8
    assert {m.name: m.value for m in P.AppError} == c


def test_status_and_fault_bits_match_c():
    s = c_enum("firmware/control/fja_ctrl.h", "FJA_STATUS_", shift=True)
    s["WARN"], s["IDENT"] = 0x40, 0x80  # fja_can_proto.h FJA_CAN_STATUS_WARN / _IDENT
    text = open(os.path.join(REPO, "firmware/app/fja_can_proto.h"), encoding="ascii").read()
    assert re.search(r"FJA_CAN_STATUS_IDENT 0x80u", text)
    assert re.search(r"FJA_CAN_STATUS_WARN 0x40u", text)
    assert {m.name: m.value for m in P.StatusBit} == s
    f = {k: 1 << v for k, v in c_xlist("firmware/common/fja_fault.h", "FJA_FAULT_BIT_LIST").items()}
    assert {m.name: m.value for m in P.FaultBit} == f


@pytest.mark.parametrize("msg,sig,enum_cls", [
    ("SET_MODE", "mode", P.Mode), ("STATUS", "mode", P.Mode), ("FAULT", "code", P.FaultCause),
    ("SET_STRUCTURE", "structure", P.Structure), ("START_IDENT", "kind", P.IdentKind),
    ("ERROR", "reason", P.CanError), ("ERROR", "app_err", P.AppError),
    ("PARAM_VALUE", "result", P.AppError), ("PARAM_VALUE", "op", P.ParamOp),
])
def test_dbc_value_tables_agree_when_present(msg, sig, enum_cls):
    """A VAL_ table names each value as the enum does; the values a frame can carry match."""
    choices = P.database[msg].signals[sig].choices
    if not choices:
        pytest.skip(f"docs/fja.dbc has no VAL_ table for {msg}.{sig}")
    for value, label in choices.items():
        assert enum_cls(value).name == label, f"{msg}.{sig} {value}"
    members = {m.value for m in enum_cls}
    if (msg, sig) == ("ERROR", "app_err"):  # fja_app_command's codes: fja_err_t
        members = {m.value for m in P.AppError if not m.name.startswith("PARAMS_")}
    assert set(choices) == members
