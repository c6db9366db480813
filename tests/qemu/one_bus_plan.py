#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""The transmitter plan of one bus (docs/can-protocol.md, "Identifier plan")
checked on a capture: joints 1..3, their CiA 402 drives 0x11..0x13, a host.

usage: one_bus_plan.py DUMP T_FROM T_TO NODE_LOG... -- VDRIVE_LOG...

DUMP is `candump -L` of the bus (every frame on it), T_FROM..T_TO (seconds,
the capture's clock) the window whose bus load is measured, NODE_LOG the
output of fja_node for joints 1, 2, 3 (in order), VDRIVE_LOG the output of
fja_vdrive for their drives (in order).

Every frame is given its one planned transmitter from its identifier (and,
for NMT, the node it addresses); a frame outside the plan fails.  A
capture cannot name the socket a frame came from, so a second transmitter
on an identifier is caught by the counts: the frames captured on it may not
exceed what its planned transmitter says it sent (candump may lose frames,
never add them), and the SYNC producer counts every SYNC it receives
(another producer's).  Prints the frames per transmitter and the bus load
over the window; exits 1 with "FAIL: ..." lines on a violation.
"""
import re
import sys

JOINTS = (1, 2, 3)
DRIVE = {n: 0x10 + n for n in JOINTS}  # joint n's drive node id
OWNER = {d: n for n, d in DRIVE.items()}
SYNC_PRODUCER = 1
CMD_PREFIX, PREFIX_MASK = 0x16000800, 0x1FFFF800
HOST_FNS = {0x01, 0x02, 0x03, 0x04, 0x05, 0x08, 0x09, 0x0B, 0x0C, 0x0D, 0x14, 0x15, 0x16, 0x18}
JOINT_FNS = {0x0E, 0x10, 0x11, 0x12, 0x13, 0x17, 0x19}
LINE = re.compile(r"^\((\d+\.\d+)\) (\S+) ([0-9A-F]+)#(R?)([0-9A-F]*)$")


def transmitter(ident, ext, data):
    """(transmitter, kind) by the plan, or (None, why)."""
    if ext:
        if (ident & PREFIX_MASK) != CMD_PREFIX:
            return None, "29-bit id outside the command prefix"
        fn, node = (ident >> 6) & 0x1F, ident & 0x3F
        if fn in HOST_FNS:
            return "host", "command"
        if fn in JOINT_FNS and node in JOINTS:
            return "joint %d" % node, "reply"
        return None, "command function 0x%02X of node %d" % (fn, node)
    if ident == 0x000:
        if len(data) != 2 or data[1] == 0:
            return None, "NMT to every node (node 0)"
        if data[1] not in OWNER:
            return None, "NMT to node 0x%02X, no drive of the plan" % data[1]
        return "joint %d" % OWNER[data[1]], "NMT"
    if ident == 0x080:
        return "joint %d" % SYNC_PRODUCER, "SYNC"
    base, node = ident & 0x780, ident & 0x7F
    if node in OWNER:
        kinds = {0x080: "EMCY", 0x180: "TPDO1", 0x280: "TPDO2", 0x580: "SDO answer",
                 0x700: "heartbeat"}
        if base in kinds:
            return "drive 0x%02X" % node, kinds[base]
        if base in (0x200, 0x600):
            return "joint %d" % OWNER[node], "RPDO1" if base == 0x200 else "SDO request"
    return None, "11-bit id 0x%03X" % ident


def counter(log, pattern):
    m = re.search(pattern, log)
    return int(m.group(1)) if m else None


def main(argv):
    if "--" not in argv or len(argv) < 5:
        print(__doc__)
        return 2
    cut = argv.index("--")
    dump, t_from, t_to = argv[1], float(argv[2]), float(argv[3])
    node_logs = [open(p).read() for p in argv[4:cut]]
    vd_logs = [open(p).read() for p in argv[cut + 1:]]
    if len(node_logs) != len(JOINTS) or len(vd_logs) != len(JOINTS):
        print("FAIL: give three node logs and three drive logs")
        return 2
    fails = []
    per_tx, per_id = {}, {}
    nmt_to = {}
    bits_worst = bits_plain = 0
    frames_window = 0
    for line in open(dump):
        m = LINE.match(line.strip())
        if not m:
            continue
        t, ident_s, rtr, data_s = float(m.group(1)), m.group(3), m.group(4), m.group(5)
        ext = len(ident_s) == 8
        ident = int(ident_s, 16)
        data = bytes.fromhex(data_s) if not rtr else b""
        tx, kind = transmitter(ident, ext, data)
        if tx is None:
            fails.append("%s#%s%s not in the plan: %s" % (ident_s, rtr, data_s, kind))
            continue
        per_tx.setdefault(tx, {}).setdefault(kind, 0)
        per_tx[tx][kind] += 1
        key = (ident, ext)
        per_id[key] = per_id.get(key, 0) + 1
        if kind == "NMT":
            nmt_to[data[1]] = nmt_to.get(data[1], 0) + 1
        if t_from <= t < t_to:
            frames_window += 1
            # worst-case stuffing (the table of docs/can-protocol.md), and none
            bits_worst += (80 if ext else 55) + 10 * len(data)
            bits_plain += (67 if ext else 47) + 8 * len(data)
    for tx in sorted(per_tx):
        kinds = ", ".join("%s %d" % (k, v) for k, v in sorted(per_tx[tx].items()))
        print("transmitter %s: %s" % (tx, kinds))
    # The counts of the planned transmitters bound the captured ones.
    prod = node_logs[JOINTS.index(SYNC_PRODUCER)]
    syncs_sent = counter(prod, r"drive \d+ steps \d+ syncs (\d+) ")
    foreign = counter(prod, r"sync producer sync_overruns \d+ sync_bad \d+ syncs_foreign (\d+)")
    if syncs_sent is None or foreign is None:
        fails.append("the SYNC producer's counters are missing from its log")
    else:
        got = per_id.get((0x080, False), 0)
        print("SYNC: captured %d, joint %d sent %d, SYNCs it received from another node %d"
              % (got, SYNC_PRODUCER, syncs_sent, foreign))
        if got > syncs_sent:
            fails.append("more SYNCs captured (%d) than the producer sent (%d)" % (got, syncs_sent))
        if foreign != 0:
            fails.append("the SYNC producer received %d SYNCs: a second producer" % foreign)
        if got < 0.95 * syncs_sent:
            fails.append("the capture lost over 5 %% of the SYNCs (%d of %d)" % (got, syncs_sent))
    for n, log, vlog in zip(JOINTS, node_logs, vd_logs):
        d = DRIVE[n]
        rpdos = counter(log, r"drive %d steps \d+ syncs \d+ rpdos (\d+) " % d)
        tpdos = counter(vlog, r"vdrive cia402 node %d syncs \d+ rpdo \d+ rpdo_bad \d+ tpdo (\d+) " % d)
        if rpdos is None or tpdos is None:
            fails.append("joint %d or drive 0x%02X: counters missing from the log" % (n, d))
            continue
        got_r = per_id.get((0x200 + d, False), 0)
        got_t = per_id.get((0x180 + d, False), 0) + per_id.get((0x280 + d, False), 0)
        print("joint %d: RPDO1 0x%03X captured %d, sent %d; drive 0x%02X: TPDOs captured %d, "
              "sent %d; NMT to it %d" % (n, 0x200 + d, got_r, rpdos, d, got_t, tpdos,
                                          nmt_to.get(d, 0)))
        if got_r > rpdos:
            fails.append("RPDO1 0x%03X: %d captured, its joint sent %d" % (0x200 + d, got_r, rpdos))
        if got_t > tpdos:
            fails.append("TPDOs of drive 0x%02X: %d captured, it sent %d" % (d, got_t, tpdos))
        if nmt_to.get(d, 0) != 2:
            fails.append("NMT to drive 0x%02X: %d frames, its joint sends 2 (reset "
                         "communication, start)" % (d, nmt_to.get(d, 0)))
        if "node id conflict" in log:
            fails.append("joint %d saw its own identifiers sent by another node" % n)
    dt = t_to - t_from
    if dt <= 0 or frames_window == 0:
        fails.append("no frames in the window %.3f..%.3f" % (t_from, t_to))
    else:
        print("bus load over %.2f s: %d frames (%.0f per s), %.1f %% of 1 Mbit/s with the "
              "worst-case stuff bits, %.1f %% without" % (dt, frames_window, frames_window / dt,
                                                        bits_worst / dt / 1e4, bits_plain / dt / 1e4))
    for f in fails:
        print("FAIL: " + f)
    return 1 if fails else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
