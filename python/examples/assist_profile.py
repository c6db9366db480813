#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""Torque-profile assistance: a periodic torque profile streamed at a fixed rate.

    PYTHONPATH=python /usr/bin/python3 python/examples/assist_profile.py \
        --iface can0 --node 1 --peak-nm 5 --period-s 1.2 --duration-s 10

The joint is put in TORQUE mode and sent SET_TORQUE at --rate-hz (default
200 Hz) with a smooth bump profile over each "stride" of --period-s (a
stand-in for a gait-phase estimate).  The streamed commands keep the
node's watchdog fed; the heartbeat thread covers any pause.  The loop stops
on the first FAULT or ERROR frame (raised as fja.JointFault / NodeError),
and the joint is disabled when the block is left, however it is left.
"""
import math
import time

from _common import fja, open_bus, parser, run


def profile(phase: float, peak_nm: float) -> float:
    """Assistance torque at gait phase 0..1: a raised-cosine bump over 20..60 %."""
    if not 0.2 <= phase <= 0.6:
        return 0.0
    return peak_nm * 0.5 * (1.0 - math.cos(2.0 * math.pi * (phase - 0.2) / 0.4))


def main() -> int:
    p = parser(__doc__.splitlines()[0])
    p.add_argument("--peak-nm", type=float, default=5.0)
    p.add_argument("--period-s", type=float, default=1.2)
    p.add_argument("--rate-hz", type=float, default=200.0)
    p.add_argument("--duration-s", type=float, default=10.0)
    args = p.parse_args()
    sent = 0
    worst = 0.0
    with open_bus(args) as (bus, _fake):
        with bus.joint(args.node) as joint:
            joint.wait_state()
            joint.set_mode(fja.Mode.TORQUE)
            t0 = time.monotonic()
            next_t = t0
            try:
                while (now := time.monotonic()) - t0 < args.duration_s:
                    tau = profile(((now - t0) / args.period_s) % 1.0, args.peak_nm)
                    joint.torque(tau)
                    sent += 1
                    st = joint.state
                    if st is not None and st.mode == fja.Mode.TORQUE:
                        worst = max(worst, abs(st.tau_des_nm - st.tau_a_nm))
                    next_t += 1.0 / args.rate_hz
                    time.sleep(max(0.0, next_t - time.monotonic()))
            except fja.JointFault as e:
                print(f"stopped: {e}")
                return 1
    print(f"{sent} torque commands in {args.duration_s:g} s; "
          f"largest |tau_des - tau_a| seen {worst:.2f} N m")
    return 0


if __name__ == "__main__":
    run(main)
