#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""The quiet joint-angle path's trade-off: command noise against transparency.

Runs build/host/host_sim/fja_sim's P1, P3 and P4 (and with --robust P5 and
P6) over a grid of the joint-angle path's numerator taps (ctrl_ph_taps, 0:
the firmware default), its corner (ctrl_ph_hz) and the quiet path's
deflection corner (ctrl_joint_fuse_hz, 0: off) and prints one markdown row
per point:

  taps  ph_hz  fuse_hz  P1 cmd_rms  P4 cmd_rms  ankle gain, lag to 8 Hz
  knee_m gain  largest P3 peak of grounded and knees (target 1 dB)  P4 ratio
  P1 mean |a3|  P1 worst |a3|
  [P5 stable runs  P6 stable of d = 1..3, worst P4 ratio]

With --png FILE it also draws the curve (P1 cmd_rms against the ankle's lag
and P4's ratio), which needs Debian's python3-matplotlib.

  tools/plot/quiet_path.py                         # the README's table
  tools/plot/quiet_path.py --ph 30 --fuse 0,120 --robust
  tools/plot/quiet_path.py --taps 6,7,8 --ph 50,52 --fuse 0
  tools/plot/quiet_path.py --png docs/figures/quiet_path.png

Exit status: 0 done; 1 the simulator failed or printed no result; 2 bad
arguments or no simulator.
"""

import argparse
import json
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))


def run(sim, protocol, extra):
    r = subprocess.run([sim, "--protocol", protocol, "--json"] + extra,
                       capture_output=True, text=True, check=False)
    if r.returncode != 0 or not r.stdout.strip():
        sys.stderr.write(r.stderr)
        raise RuntimeError(f"fja_sim --protocol {protocol} {' '.join(extra)} failed")
    return json.loads(r.stdout.splitlines()[0])


def point(sim, taps, ph, fuse, robust):
    extra = ["--ctrl.design.ph_hz", str(ph), "--ctrl.joint_fuse_hz", str(fuse)]
    if taps > 0:
        extra += ["--ctrl.design.ph_taps", str(taps)]
    p1 = next(r for r in run(sim, "P1", extra)["rows"] if r["control"] == "full")
    p3 = {c["case"]: c for c in run(sim, "P3", extra)["cases"]}
    p4 = run(sim, "P4", extra)
    row = {
        "taps": taps, "ph": ph, "fuse": fuse,
        "p1_cmd": p1["cmd_rms"], "p1_clip": p1["clip_frac"], "p1_a3w": p1["a3_worst"],
        "p1_a3": p1["a3"],
        "p4_cmd": p4["cmd_rms_full"], "p4_clip": p4["clip_frac_full"],
        "p4_pct": 100.0 * p4["rms_full"] / p4["rms_none"],
        "ankle_db": p3["ankle_f"]["max_gain_db_8hz"], "ankle_deg": p3["ankle_f"]["max_lag_deg_8hz"],
        "knee_db": p3["knee_m"]["max_gain_db_8hz"],
        "peak_db": max(c["peak_db"] for c in p3.values() if c["case"] != "ankle_f"),
    }
    if robust:
        p5 = run(sim, "P5", extra)
        runs = p5.get("runs", [])
        row["p5"] = (sum(1 for r in runs if r.get("stable")), len(runs))
        p6 = run(sim, "P6", extra).get("runs", [])
        row["p6"] = (sum(1 for r in p6 if r.get("stable")), len(p6),
                     100.0 * max((r["p4_ratio"] for r in p6), default=float("nan")))
    return row


def fmt(r):
    taps = f"{r['taps']}" if r["taps"] > 0 else "default"
    s = (f"| {taps} | {r['ph']:g} Hz | {r['fuse']:g} Hz | {r['p1_cmd']:.2f} N m | {r['p4_cmd']:.2f} N m | "
         f"{r['ankle_db']:.2f} dB, {r['ankle_deg']:.1f} deg | {r['knee_db']:.2f} dB | {r['peak_db']:.2f} dB | "
         f"{r['p4_pct']:.2f} % | {abs(r['p1_a3']):.2e} | {r['p1_a3w']:.2e} |")
    if r["p1_clip"] > 0 or r["p4_clip"] > 0:
        s += f" clips {100 * max(r['p1_clip'], r['p4_clip']):.0f} % |"
    if "p5" in r:
        s += f" {r['p5'][0]} of {r['p5'][1]} | {r['p6'][0]} of {r['p6'][1]}, {r['p6'][2]:.2f} % |"
    return s


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sim", default=os.path.join(ROOT, "build/host/host_sim/fja_sim"))
    ap.add_argument("--taps", default="0", help="ctrl_ph_taps values (2..8; 0: the default)")
    ap.add_argument("--ph", default="50,40,30,25", help="ctrl_ph_hz values, comma separated")
    ap.add_argument("--fuse", default="0,200,150,120,100", help="ctrl_joint_fuse_hz values (0: off)")
    ap.add_argument("--robust", action="store_true",
                    help="also run P5 (stable runs of its 14) and P6 (stable declared delays, worst P4 ratio)")
    ap.add_argument("--png", help="draw the curve into this file")
    a = ap.parse_args()
    if not os.access(a.sim, os.X_OK):
        sys.stderr.write(f"quiet_path.py: no simulator at {a.sim} (build the host preset)\n")
        return 2
    try:
        tapss = [int(x) for x in a.taps.split(",")]
        phs = [float(x) for x in a.ph.split(",")]
        fuses = [float(x) for x in a.fuse.split(",")]
    except ValueError:
        sys.stderr.write("quiet_path.py: --taps, --ph and --fuse take numbers separated by commas\n")
        return 2
    if any(t != 0 and not 2 <= t <= 8 for t in tapss):
        sys.stderr.write("quiet_path.py: --taps takes 2 .. 8 (0: the default)\n")
        return 2
    print("| `ctrl_ph_taps` | `ctrl_ph_hz` | `ctrl_joint_fuse_hz` | P1 cmd_rms | P4 cmd_rms "
          "| ankle gain, lag to 8 Hz | male knee gain | peak, grounded and knees | P4 ratio | P1 mean `|a3|` | P1 worst `|a3|` |"
          + (" P5 stable | P6 stable, worst P4 |" if a.robust else ""))
    print("|---|---|---|---|---|---|---|---|---|---|---|" + ("---|---|" if a.robust else ""))
    rows = []
    try:
        for taps in tapss:
            for ph in phs:
                for fuse in fuses:
                    r = point(a.sim, taps, ph, fuse, a.robust)
                    rows.append(r)
                    print(fmt(r), flush=True)
    except RuntimeError as e:
        sys.stderr.write(f"quiet_path.py: {e}\n")
        return 1
    if a.png:
        try:
            import matplotlib
            matplotlib.use("Agg")
            import matplotlib.pyplot as plt
        except ImportError:
            sys.stderr.write("quiet_path.py: --png needs python3-matplotlib\n")
            return 2
        fig, ax = plt.subplots(1, 2, figsize=(10, 4))
        # colour: the corner; line and marker: the taps
        styles = ["o-", "s--", "^:", "d-."]
        for it, taps in enumerate(tapss):
            for ip, ph in enumerate(phs):
                pts = [r for r in rows if r["taps"] == taps and r["ph"] == ph
                       and r["p1_clip"] == 0 and r["p4_clip"] == 0]
                lab = f"ph {ph:g} Hz" + (f", {taps} taps" if taps > 0 else "")
                st = styles[it % len(styles)]
                col = f"C{ip % 10}"
                ax[0].plot([r["ankle_deg"] for r in pts], [r["p1_cmd"] for r in pts], st, color=col, label=lab)
                ax[1].plot([r["p4_pct"] for r in pts], [r["p1_cmd"] for r in pts], st, color=col, label=lab)
                for r in pts:
                    ax[0].annotate(f"{r['fuse']:g}", (r["ankle_deg"], r["p1_cmd"]), fontsize=7)
        ax[0].axvline(10, color="grey", ls="--")
        ax[1].axvline(1, color="grey", ls="--")
        for x in ax:
            x.axhline(3, color="grey", ls=":")
            x.set_ylabel("P1 cmd_rms [N m]")
            x.grid(True, alpha=0.3)
        ax[0].set_xlabel("ankle lag to 8 Hz [deg] (labels: joint_fuse_hz, 0 = off)")
        ax[1].set_xlabel("P4 ratio [%]")
        ax[0].legend(fontsize=8)
        fig.suptitle("Quiet joint-angle path: command noise against transparency (runs that clip left out)")
        fig.tight_layout()
        fig.savefig(a.png, dpi=120)
    return 0


if __name__ == "__main__":
    sys.exit(main())
