# SPDX-License-Identifier: Apache-2.0
"""The DBC reader and codec on small DBC texts of their own."""
import math

import pytest

from fja import dbc

TEXT = '''VERSION ""
BO_ 65 CMD: 7 HOST
 SG_ mode : 0|8@1+ (1,0) [0|3] "" JOINT
 SG_ angle : 8|16@1- (0.0001,0) [-3.2767|3.2767] "rad" JOINT
 SG_ gain : 24|16@1+ (0.01,0) [0|655.35] "N m/rad" JOINT
 SG_ flag : 40|1@1+ (1,0) [0|1] "" JOINT
 SG_ half : 41|8@1- (0.5,0) [-64|63.5] "" JOINT
BO_ 129 VAL: 4 HOST
 SG_ tau : 0|32@1- (1,0) [-1000|1000] "N m" JOINT
SIG_VALTYPE_ 129 tau : 1;
VAL_ 65 mode 0 "DISABLED" 1 "ZERO_TORQUE" 2 "TORQUE" 3 "IMPEDANCE" ;
'''


@pytest.fixture
def db():
    return dbc.parse(TEXT)


def test_messages_signals_and_function_codes(db):
    assert set(db.messages) == {"CMD", "VAL"}
    assert db["CMD"].function == 1 and db.by_function(2).name == "VAL"
    s = db["CMD"].signals["angle"]
    assert (s.start, s.length, s.signed, s.scale, s.unit) == (8, 16, True, 0.0001, "rad")
    assert db["VAL"].signals["tau"].is_float


def test_value_tables_are_read(db):
    assert db["CMD"].signals["mode"].choices == {0: "DISABLED", 1: "ZERO_TORQUE", 2: "TORQUE",
                                                 3: "IMPEDANCE"}
    assert db["CMD"].signals["angle"].choices == {}


def test_round_trip_and_rounding_half_away_from_zero(db):
    m = db["CMD"]
    data = m.encode({"mode": 2, "angle": -0.5, "gain": 120.25, "flag": 1, "half": -0.75})
    assert data[0] == 2
    assert int.from_bytes(data[1:3], "little", signed=True) == -5000
    assert int.from_bytes(data[3:5], "little") == 12025
    got = m.decode(data)
    assert got["mode"] == 2 and got["flag"] == 1
    assert got["angle"] == pytest.approx(-0.5) and got["gain"] == pytest.approx(120.25)
    assert got["half"] == -1.0  # -1.5 LSB rounds away from zero, to -2 LSB
    assert m.decode(m.encode(dict(got, half=0.25)))["half"] == 0.5  # +0.5 LSB -> 1 LSB


def test_out_of_range_and_non_finite_values_are_refused(db):
    m = db["CMD"]
    ok = {"mode": 0, "angle": 0.0, "gain": 0.0, "flag": 0, "half": 0.0}
    for field, bad in (("angle", 3.3), ("gain", -0.01), ("mode", 256), ("flag", 2),
                       ("angle", math.nan)):
        with pytest.raises(dbc.EncodeError):
            m.encode(dict(ok, **{field: bad}))
    with pytest.raises(dbc.EncodeError):
        db["VAL"].encode({"tau": math.inf})
    with pytest.raises(dbc.EncodeError):
        m.encode({"mode": 0})


def test_float_signal_is_binary32(db):
    data = db["VAL"].encode({"tau": -3.75})
    assert data == bytes.fromhex("000070c0")
    assert db["VAL"].decode(data)["tau"] == -3.75


def test_a_wrong_length_is_a_decode_error(db):
    with pytest.raises(dbc.DecodeError):
        db["CMD"].decode(b"\0" * 5)


def test_value_type_of_an_unknown_signal_is_an_error():
    with pytest.raises(ValueError):
        dbc.parse(TEXT + "SIG_VALTYPE_ 129 nothing : 1;\n")


def test_big_endian_signals_are_refused():
    with pytest.raises(ValueError):
        dbc.parse('BO_ 65 X: 1 HOST\n SG_ a : 7|8@0+ (1,0) [0|1] "" JOINT\n')
