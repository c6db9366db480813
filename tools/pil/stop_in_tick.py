#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""stop_in_tick.py - a stop that arrives while the board image's tick runs (a check).

    stop_in_tick.py --qemu qemu-system-arm --tools arm-none-eabi- \\
        --board-image fja_stm32f405.elf [--can-above-tick]

Runs the unmodified board image on QEMU (board_run.py): the joint in
zero-torque mode, then, at the entry of a tick, SET_MODE DISABLED for the
node in the receive FIFO and CAN1_RX0 pended, as bxCAN raises it when a
frame arrives.  The receive interrupt shares the tick's priority
(fja_board_hw.h), so it must run only once the tick has returned: on the
tick's own stack frame (the same stack pointer at its entry, tail-chained)
and after the image counted the tick.  The stop must then act on the next
tick: the controller DISABLED at the entry of the tick after it.
--can-above-tick first sets the CAN interrupts above the tick (0 and 1),
as the board once had them: the receive interrupt then preempts the tick,
which the check must report.
Exit status 0 when all holds, 1 when not.
"""

import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import board_run  # noqa: E402

MODES = {0: "DISABLED", 1: "ZERO_TORQUE", 2: "TORQUE", 3: "IMPEDANCE"}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--qemu", default="qemu-system-arm")
    ap.add_argument("--tools", default="arm-none-eabi-")
    ap.add_argument("--board-image", required=True)
    ap.add_argument("--can-above-tick", action="store_true",
                    help="set CAN1_RX0 and CAN1_SCE above the tick (priorities 0 and 1) first")
    a = ap.parse_args()
    at = 12
    r = board_run.stop_during_tick(a.qemu, a.tools, a.board_image, a.can_above_tick, at)
    print("tick %d: mode %s at its entry; SET_MODE DISABLED for node %d in the receive FIFO "
          "and CAN1_RX0 pended there%s" % (at, MODES.get(r["modes"][0], r["modes"][0]),
                                           board_run.NODE,
                                           " (CAN interrupts set above the tick)"
                                           if a.can_above_tick else ""))
    print("the receive interrupt entered with sp 0x%08x (the tick's entry: 0x%08x), "
          "board.ticks %d (%d at the tick's entry)" % (r["sp_rx"], r["sp_tick"],
                                                       r["ticks_at_rx"], r["ticks_at_entry"]))
    if r["nested"]:
        print("nested: the receive interrupt preempted the tick (%d B below its stack "
              "pointer): FAIL" % (r["sp_tick"] - r["sp_rx"]))
        return 1
    print("not nested: it ran once the tick had returned, on the same frame")
    print("tick %d: mode %s at its entry, the FIFO holding %d frames; tick %d: mode %s at "
          "its entry" % (at + 1, MODES.get(r["modes"][1], r["modes"][1]), r["fifo"], at + 2,
                         MODES.get(r["modes"][2], r["modes"][2])))
    ok = r["modes"][0] == 1 and r["fifo"] == 0 and r["modes"][2] == 0
    print("the stop acted on the tick after the one it arrived in: %s" %
          ("yes" if ok else "NO: FAIL"))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
