# SPDX-License-Identifier: Apache-2.0
"""Frames of another device on a joint's own identifiers, from python-can.

usage: foreign_frames.py IFACE NODE

The joint NODE runs TORQUE (the scenario set it).  On every identifier the
joint itself sends on (docs/can-protocol.md: FAULT, ERROR, STATUS,
IDENT_LOG, VERSION, PARAM_VALUE and STATE, 0x16000800 | fn << 6 | node, and
its drive's CUR, 0x16000000 | 7 << 6 | node) this puts one remote request
(DLC 0), as a CANopen master or a bus analyser asks, and one data frame whose
content the joint never sent, 20 ms apart.  Then it listens for 1 s.

Fails unless the joint's STATUS frames keep coming, every one of them in
TORQUE with no fault bit, and the joint sends no FAULT and no ERROR frame
from the first injected frame to the end.  Prints what it saw, one
"key value" per line; a failed check is a "FAIL: ..." line and exit 1.
"""
import sys
import time

import can

CMD_PREFIX = 0x16000800
DL_PREFIX = 0x16000000
FN = {"FAULT": 0x0E, "ERROR": 0x10, "STATUS": 0x11, "IDENT_LOG": 0x12, "VERSION": 0x13,
      "PARAM_VALUE": 0x17, "STATE": 0x19}
FN_CUR = 0x07
MODE_TORQUE = 2


def fail(msg):
    print(f"FAIL: {msg}", flush=True)
    sys.exit(1)


def main():
    if len(sys.argv) != 3:
        print(__doc__)
        sys.exit(2)
    iface, node = sys.argv[1], int(sys.argv[2])
    ids = {name: CMD_PREFIX | fn << 6 | node for name, fn in FN.items()}
    ids["CUR"] = DL_PREFIX | FN_CUR << 6 | node
    # python-can does not hear its own frames (receive_own_messages off):
    # what arrives on FAULT or ERROR is the joint's.
    # The kernel filters: only STATUS, FAULT and ERROR of the joint reach
    # this slow reader, not the drive link's 2000 frames a second.
    bus = can.Bus(interface="socketcan", channel=iface, receive_own_messages=False,
                  can_filters=[{"can_id": ids[n], "can_mask": 0x1FFFFFFF, "extended": True}
                               for n in ("STATUS", "FAULT", "ERROR")])
    statuses = []
    reports = []

    def take(until):
        while True:
            left = until - time.monotonic()
            if left <= 0:
                return
            m = bus.recv(timeout=left)
            if m is None or not m.is_extended_id or m.is_remote_frame:
                continue
            if m.arbitration_id == ids["STATUS"] and m.dlc == 8:
                statuses.append(bytes(m.data))
            elif m.arbitration_id in (ids["FAULT"], ids["ERROR"]):
                reports.append(m)

    # The joint runs before anything is put on the bus.
    take(time.monotonic() + 0.5)
    if not statuses:
        fail("no STATUS from the joint before the foreign frames")
    if statuses[-1][0] != MODE_TORQUE or statuses[-1][2] != 0:
        fail(f"the joint is not running TORQUE without a fault: STATUS {statuses[-1].hex()}")
    before = len(statuses)
    reports.clear()
    sent = 0
    for name, ident in ids.items():
        # A remote request, DLC 0: the emulated SJA1000 of this QEMU (7.2,
        # Debian 12) keeps a remote request's DLC worth of data bytes in its
        # receive FIFO and misaligns it, garbling every later frame the
        # receiving controller takes (node_joint ignores remote requests of
        # any DLC: its unit test).
        t_send = time.time()
        bus.send(can.Message(arbitration_id=ident, is_extended_id=True, is_remote_frame=True,
                             dlc=0))
        take(time.monotonic() + 0.02)
        # Content the joint never sent.  On CUR a DLC of 2, which the drive on
        # the same bus refuses: a foreign current is not to be applied.
        data = bytes([0xA5, 0x5A, 0xC3, 0x3C, 0x96, 0x69, 0xF0, 0x0F]) if name != "CUR" \
            else bytes([0xA5, 0x5A])
        bus.send(can.Message(arbitration_id=ident, is_extended_id=True, data=data))
        sent += 2
        take(time.monotonic() + 0.02)
        print(f"sent {name} 0x{ident:08X} remote request and data frame at {t_send:.6f}",
              flush=True)
    take(time.monotonic() + 1.0)
    bus.shutdown()
    after = statuses[before:]
    print(f"frames_sent {sent}")
    print(f"status_after {len(after)}")
    print(f"fault_or_error_frames {len(reports)}")
    for m in reports:
        print(f"report 0x{m.arbitration_id:08X} {bytes(m.data).hex()}")
    if reports:
        fail(f"the joint sent {len(reports)} FAULT or ERROR frame(s)")
    # 1.3 s at the default 100 Hz STATUS: well over 50 even in the emulator.
    if len(after) < 50:
        fail(f"only {len(after)} STATUS frames after the foreign frames")
    bad = [s.hex() for s in after if s[0] != MODE_TORQUE or s[2] != 0]
    if bad:
        fail(f"{len(bad)} STATUS frames not TORQUE without a fault, first {bad[0]}")
    print("ok the joint ran on in TORQUE and reported nothing", flush=True)


if __name__ == "__main__":
    main()
