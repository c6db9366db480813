#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""The declared current-loop time constant: what declaring it does.

For each pair (the plant's current-loop time constant, the one declared in
the configuration), runs build/host/host_sim/fja_sim --protocol all --json
(plant_current_tau_s, ctrl_current_tau_s) and the design tool's margins
(build/host/tools/design/fja_design --json), and prints two markdown tables:

  1. the protocol figures: P1 mean a2, a3, worst |a3|, cmd_rms; P2 max dev;
     P3 grounded / ankle / male knee gain and lag to 8 Hz, grounded and male
     knee peak; P4 ratio; P5 stable runs (and which are not); P6 P4 ratio
     for d = 1, 2, 3;
  2. the design tool's margins per human case: the extra undeclared delay
     (ticks) and the slowest current loop (ms) the linear loop tolerates.

  tools/plot/current_lag.py                       # the README's tables
  tools/plot/current_lag.py --pairs 0.2:0,0.2:0.2

Pairs are plant:declared in ms, comma separated.  Exit status: 0 done; 1 a
tool failed or printed no result; 2 bad arguments or no tool.
"""

import argparse
import json
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
if HERE not in sys.path:
    sys.path.insert(0, HERE)
from plot_results import PlotError, parse_json_lines  # noqa: E402  (the simulator's JSON lines)


def keys(plant_ms, decl_ms):
    return ["--plant_current_tau_s", repr(plant_ms * 1e-3), "--ctrl.design.current_tau_s", repr(decl_ms * 1e-3)]


def run_sim(sim, extra, protocol="all"):
    """fja_sim --protocol PROTOCOL --json: its objects by protocol, every
    one that PROTOCOL names present (all: P1 to P6)."""
    r = subprocess.run([sim, "--protocol", protocol, "--json"] + extra,
                       capture_output=True, text=True, check=False)
    try:
        out = parse_json_lines(r.stdout, "fja_sim")
    except PlotError:
        out = {}
    need = ("P1", "P2", "P3", "P4", "P5", "P6") if protocol == "all" else (protocol,)
    if r.returncode not in (0, 1) or not all(p in out for p in need):
        sys.stderr.write(r.stderr)
        raise RuntimeError(f"fja_sim --protocol {protocol} {' '.join(extra)} failed")
    return out


def run_design(design, extra):
    r = subprocess.run([design, "--json"] + extra, capture_output=True, text=True, check=False)
    try:
        return json.loads(r.stdout)
    except ValueError as e:
        sys.stderr.write(r.stderr)
        raise RuntimeError(f"fja_design {' '.join(extra)} printed no result") from e


def sim_row(plant_ms, decl_ms, o):
    p1 = next(r for r in o["P1"]["rows"] if r["control"] == "full")
    p3 = {c["case"]: c for c in o["P3"]["cases"]}
    p4 = o["P4"]
    p5 = o["P5"]["runs"]
    bad = [r["perturbation"] for r in p5 if not r["stable"]]
    p6 = " / ".join(f"{100 * r['p4_ratio']:.2f}" + ("" if r["stable"] else " (unstable)")
                    for r in o["P6"]["runs"])
    g, a, k = p3["grounded"], p3["ankle_f"], p3["knee_m"]
    return (f"| {plant_ms:g} | {decl_ms:g} | {p1['a2']:.2e}, {p1['a3']:.2e}, {p1['a3_worst']:.2e} | "
            f"{o['P1']['cmd_rms']:.2f} | {o['P2']['max_dev']:.4f} | "
            f"{g['max_gain_db_8hz']:.2f} dB {g['max_lag_deg_8hz']:.2f} deg, peak {g['peak_db']:.2f} | "
            f"{a['max_gain_db_8hz']:.2f} dB {a['max_lag_deg_8hz']:.2f} deg | "
            f"{k['max_gain_db_8hz']:.2f} dB {k['max_lag_deg_8hz']:.2f} deg, peak {k['peak_db']:.2f} | "
            f"{100 * p4['rms_full'] / p4['rms_none']:.3f} % | "
            f"{len(p5) - len(bad)} of {len(p5)}" + (f" (not {', '.join(bad)})" if bad else "") +
            f" | {p6} |")


def design_row(plant_ms, decl_ms, o):
    cells = []
    for c in o["cases"]:
        ms = 1e3 * c["current_tau_max_s"]
        cells.append(f"{c['delay_margin_ticks']}, {ms:.2f} ms" if c["stable"] else "unstable")
    return f"| {plant_ms:g} | {decl_ms:g} | " + " | ".join(cells) + " |", [c["case"] for c in o["cases"]]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sim", default=os.path.join(ROOT, "build/host/host_sim/fja_sim"))
    ap.add_argument("--design", default=os.path.join(ROOT, "build/host/tools/design/fja_design"))
    ap.add_argument("--pairs", default="0.2:0,0.2:0.2,1:0,1:1,2:0,2:2",
                    help="plant:declared current-loop time constants in ms, comma separated")
    a = ap.parse_args()
    for tool in (a.sim, a.design):
        if not os.access(tool, os.X_OK):
            sys.stderr.write(f"current_lag.py: no {tool} (build the host preset)\n")
            return 2
    try:
        pairs = [tuple(float(x) for x in p.split(":")) for p in a.pairs.split(",")]
        if any(len(p) != 2 or p[0] < 0 or p[1] < 0 for p in pairs):
            raise ValueError
    except ValueError:
        sys.stderr.write("current_lag.py: --pairs takes plant:declared pairs in ms, comma separated\n")
        return 2
    print("| plant [ms] | declared [ms] | P1 mean a2, a3; worst \\|a3\\| | P1 cmd_rms [N m] | P2 max dev [N m] "
          "| P3 grounded | P3 ankle | P3 male knee | P4 ratio | P5 stable | P6 P4 ratio, d = 1 / 2 / 3 [%] |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    drows = []
    names = []
    try:
        for plant_ms, decl_ms in pairs:
            print(sim_row(plant_ms, decl_ms, run_sim(a.sim, keys(plant_ms, decl_ms))), flush=True)
            row, names = design_row(plant_ms, decl_ms, run_design(a.design, keys(plant_ms, decl_ms)))
            drows.append(row)
    except RuntimeError as e:
        sys.stderr.write(f"current_lag.py: {e}\n")
        return 1
    print()
    print("Design tool, per case: extra undeclared delay [ticks], slowest current loop [ms]")
    print()
    print("| plant [ms] | declared [ms] | " + " | ".join(names) + " |")
    print("|---|---|" + "---|" * len(names))
    for r in drows:
        print(r)
    return 0


if __name__ == "__main__":
    sys.exit(main())
