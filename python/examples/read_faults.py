#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""Read a joint's faults: what is latched now, the counters since boot, new FAULT frames.

    PYTHONPATH=python /usr/bin/python3 python/examples/read_faults.py \
        --iface can0 --node 1 [--watch-s 5] [--clear]

Prints the latched fault bits and status of the latest STATUS, the
parameter fault_count.<cause> of every cause (latchings since boot) with
the boot status and warnings, and every FAULT frame that arrives within
--watch-s, by cause name, with its tick and value.  --clear sends
CLEAR_FAULT at the end.  With --fake, the fake joint is put in ZERO_TORQUE
and left without a heartbeat, so its command watchdog trips: the run shows
a WATCHDOG fault arriving.
"""

from _common import fja, open_bus, parser, run
from fja import params


def main() -> int:
    p = parser(__doc__.splitlines()[0])
    p.add_argument("--watch-s", type=float, default=2.0)
    p.add_argument("--clear", action="store_true", help="send CLEAR_FAULT at the end")
    args = p.parse_args()
    with open_bus(args) as (bus, fake):
        joint = bus.joint(args.node)
        st = joint.wait_state()
        print(f"node {args.node}: mode {st.mode.name}, fault bits {st.faults!r}, "
              f"status {st.status!r}")
        for prm in params.TABLE:
            if prm.name.startswith("fault_count.") or prm.name in ("boot", "warnings"):
                print(f"  {prm.name:28s} {joint.params.get(prm.name)}")
        if fake is not None:
            # Demonstration only: a mode held with no heartbeat, so the watchdog trips.
            joint.set_mode(fja.Mode.ZERO_TORQUE)
            joint._stop_heartbeat()
        seen = 0
        try:
            while True:
                ev = joint.wait_fault(timeout_s=args.watch_s)
                seen += 1
                print(f"FAULT {ev.cause_name} (code {ev.code}) at tick {ev.tick}, "
                      f"value {ev.value:.6g} {fja.JointFault(ev.node, ev.code, 0, 0).value_unit}")
        except fja.NodeSilent:
            pass
        print(f"{seen} FAULT frame(s) in {args.watch_s:g} s")
        if args.clear:
            st = joint.clear_fault()
            print(f"cleared: mode {st.mode.name}, fault bits {st.faults!r}")
        joint.close()
    return 0


if __name__ == "__main__":
    run(main)
