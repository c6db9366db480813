#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""Where the control targets meet and where they conflict, over design points.

usage: trade_space.py margins [--grid JSON] [--design PATH]
       trade_space.py targets [--point K=V,K=V ...] [--cal] [--sim PATH]

margins: runs the design tool (build/host/tools/design/fja_design --json) on
  every point of a grid of controller settings and prints, for each linear
  margin to undeclared delay (0, 1, 2 ... ticks), the best figures of the
  ankle (P3 ankle_f: gain and lag to 8 Hz) found with that margin, the
  point that gives them, and how many points meet all of P3's targets
  linearly (ankle within 1 dB and 10 deg; grounded and knees within 0.5 dB
  and 5 deg).  Then the same for the slowest current loop tolerated, in
  steps of 0.5 ms.  The grid is a JSON object of design-tool keys and value
  lists; the default (720 points) takes about 7 minutes with --jobs 2.

targets: runs the simulator (build/host/host_sim/fja_sim --protocol all
  --json, and with --cal also --protocol CAL with the README's encoder
  error) on each point and prints one markdown row per point: the targets
  it misses, with the figure beside its target.  Each --point is
  a comma-separated list of fja_sim keys (empty: the defaults); about 25 s
  of one core per point, 60 s more with --cal.

  tools/plot/trade_space.py margins
  tools/plot/trade_space.py targets --point "" --point ctrl.design.current_tau_s=2e-4 --cal

Exit status: 0 done; 1 a tool failed or printed no result; 2 bad arguments
or no tool.
"""

import argparse
import itertools
import json
import os
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
if HERE not in sys.path:
    sys.path.insert(0, HERE)
from current_lag import run_design, run_sim  # noqa: E402  (the tools' JSON readers)

DEFAULT_GRID = {
    "ctrl.design.lq_r": [1e-7, 2e-7, 4e-7],
    "ctrl.design.q_hz": [20, 25, 30, 35, 40],
    "ctrl.design.q_extra_poles": [0, 1, 2],
    "ctrl.design.ph_hz": [50, 60, 80, 100],
    "ctrl.design.ph_taps": [6, 8],
    "ctrl.design.current_tau_s": [0, 2e-4],
}

# The README's joint-encoder error for --protocol CAL ("Joint-encoder calibration").
CAL_ERROR = ["--enc-err-h1-counts", "3", "--enc-err-h1-phase-deg", "30",
             "--enc-err-h2-counts", "1.5", "--enc-err-h2-phase-deg", "100",
             "--enc-err-h4-counts", "0.7", "--enc-err-h4-phase-deg", "200",
             "--enc-err-h8-counts", "0.3", "--enc-err-h8-phase-deg", "300"]


class UsageError(Exception):
    pass


def refused(tool, args):
    """A usage error (exit 2) of the tool on these arguments is ours."""
    r = subprocess.run([tool] + args, capture_output=True, text=True, check=False)
    if r.returncode == 2:
        lines = (r.stderr or r.stdout).strip().splitlines()
        raise UsageError(lines[0] if lines else f"{os.path.basename(tool)}: usage error")


def p3_linear_ok(cases):
    """P3's targets on the design tool's linear figures."""
    for c in cases:
        g, lag = c["max_gain_db_8hz"], c["max_lag_deg_8hz"]
        if c["case"] == "ankle_f":
            if not (g <= 1.0 and lag <= 10.0):
                return False
        elif not (g <= 0.5 and lag <= 5.0):
            return False
    return all(c["stable"] for c in cases)


def point_label(point):
    def short(k):
        for prefix in ("ctrl.design.", "ctrl.", "ctrl_"):
            if k.startswith(prefix):
                return k[len(prefix):]
        return k
    return ", ".join(f"{short(k)} {v:g}" for k, v in point.items())


def margins(a):
    try:
        grid = json.loads(a.grid) if a.grid else DEFAULT_GRID
        if not isinstance(grid, dict) or not grid or not all(
                isinstance(v, list) and v and all(isinstance(x, (int, float)) for x in v)
                for v in grid.values()):
            raise ValueError
    except ValueError:
        raise UsageError("--grid takes a JSON object of keys and non-empty lists of numbers")
    def design_args(vals):
        args = ["--sweep", "0"]
        for k, v in zip(grid, vals):
            args += ["--" + k, repr(v)]
        return args

    refused(a.design, design_args(next(itertools.product(*grid.values()))))

    def one(vals):
        return dict(zip(grid, vals)), run_design(a.design, design_args(vals))

    rows = []
    with ThreadPoolExecutor(a.jobs) as ex:
        results = list(ex.map(one, itertools.product(*grid.values())))
    for point, d in results:
        cases = d["cases"]
        ankle = next(c for c in cases if c["case"] == "ankle_f")
        rows.append({
            "point": point,
            "delay": min(c["delay_margin_ticks"] for c in cases),
            "tau_ms": min(1e3 * c["current_tau_max_s"] for c in cases),
            "ankle_db": ankle["max_gain_db_8hz"],
            "ankle_deg": ankle["max_lag_deg_8hz"],
            "p3_ok": p3_linear_ok(cases),
        })
    n = len(rows)
    print(f"{n} design points; linear loop (the design tool), worst human case")
    print()

    def table(title, levels, has_level):
        print(f"| {title} | points | meeting P3 linearly | best ankle gain [dB] | best ankle lag [deg] "
              "| point of the best ankle (largest of gain / 1 dB and lag / 10 deg) |")
        print("|---|---|---|---|---|---|")
        for lev, name in levels:
            sel = [r for r in rows if has_level(r, lev)]
            if not sel:
                print(f"| {name} | 0 | 0 | | | |")
                continue
            best = min(sel, key=lambda r: max(r["ankle_db"] / 1.0, r["ankle_deg"] / 10.0))
            print(f"| {name} | {len(sel)} | {sum(r['p3_ok'] for r in sel)} | "
                  f"{min(r['ankle_db'] for r in sel):.2f} | {min(r['ankle_deg'] for r in sel):.2f} | "
                  f"{point_label(best['point'])}: {best['ankle_db']:.2f} dB, {best['ankle_deg']:.2f} deg |")
        print()

    top = max(r["delay"] for r in rows)
    table("undeclared delay tolerated", [(k, f">= {k} ticks") for k in range(0, max(top, 0) + 1)],
          lambda r, k: r["delay"] >= k)
    steps = [0.5 * k for k in range(2, 13)]
    table("current loop tolerated", [(s, f">= {s:g} ms") for s in steps if any(r["tau_ms"] >= s for r in rows)],
          lambda r, s: r["tau_ms"] >= s)
    return 0


def check(miss, name, value, limit, ok):
    if not ok:
        miss.append(f"{name} {value:.3g} ({limit})")


def missed_targets(o, cal):
    """The control targets (docs/results.md) that the figures of one point miss."""
    miss = []
    p1 = o["P1"]
    full = next(r for r in p1["rows"] if r["control"] == "full")
    floor_a3 = abs(p1["encoder_floor"]["a3"])
    check(miss, "P1 a1", full["a1"], "1.3e-3", abs(full["a1"]) <= 1.3e-3)
    check(miss, "P1 a2", full["a2"], "1.5e-4", abs(full["a2"]) <= 1.5e-4)
    check(miss, "P1 a3", full["a3"], f"{floor_a3 + 2e-5:.3g}", abs(full["a3"]) <= floor_a3 + 2e-5)
    check(miss, "P1 worst a2", full["a2_worst"], "3e-4", full["a2_worst"] <= 3e-4)
    check(miss, "P1 worst a3", full["a3_worst"], "2e-4", full["a3_worst"] <= 2e-4)
    check(miss, "P1 cmd_rms", p1["cmd_rms"], "3", p1["cmd_rms"] <= 3.0)
    check(miss, "P1 clip", p1["clip_frac"], "0", p1["clip_frac"] == 0)
    p2 = o["P2"]
    check(miss, "P2 slope", p2["slope"], "1 +- 1e-3", abs(p2["slope"] - 1.0) <= 1e-3)
    check(miss, "P2 offset", p2["offset"], "0.04", abs(p2["offset"]) <= 0.04)
    check(miss, "P2 max dev", p2["max_dev"], "0.05", p2["max_dev"] <= 0.05)
    check(miss, "P2 R^2", p2["r2"], "0.99999", p2["r2"] >= 0.99999)
    for c in o["P3"]["cases"]:
        n, g, lag = c["case"], c["max_gain_db_8hz"], c["max_lag_deg_8hz"]
        if n == "ankle_f":
            check(miss, "P3 ankle gain", g, "1 dB", abs(g) <= 1.0)
            check(miss, "P3 ankle lag", lag, "10 deg", lag <= 10.0)
            continue
        check(miss, f"P3 {n} gain", g, "0.5 dB", abs(g) <= 0.5)
        check(miss, f"P3 {n} lag", lag, "5 deg", lag <= 5.0)
        check(miss, f"P3 {n} peak", c["peak_db"], "1 dB", c["peak_db"] <= 1.0)
        if n == "grounded":
            check(miss, "P3 bandwidth", c["bw_3db_hz"], "30 Hz", c["bw_3db_hz"] >= 30.0)
    p4 = o["P4"]
    ratio = p4["rms_full"] / p4["rms_none"]
    check(miss, "P4 ratio %", 100 * ratio, "1", ratio <= 0.01)
    check(miss, "P4 cmd_rms", p4["cmd_rms_full"], "3", p4["cmd_rms_full"] <= 3.0)
    check(miss, "P4 clip", p4["clip_frac_full"], "0", p4["clip_frac_full"] == 0)
    for r in o["P5"]["runs"]:
        if not r["stable"]:
            miss.append(f"P5 {r['perturbation']} not stable")
        if r.get("seeds", 1) > 1:
            check(miss, "P5 noise a2", r["a2"], "5e-4", abs(r["a2"]) <= 5e-4)
            check(miss, "P5 noise a3", r["a3"], "2e-4", abs(r["a3"]) <= 2e-4)
            check(miss, "P5 noise P4 %", 100 * r["p4_ratio"], "1.5", r["p4_ratio"] <= 0.015)
    for r in o["P6"]["runs"]:
        d = r["delay_ticks"]
        if not r["stable"]:
            miss.append(f"P6 d={d} not stable")
        check(miss, f"P6 d={d} P4 %", 100 * r["p4_ratio"], "1.5", r["p4_ratio"] <= 0.015)
        for c in r["cases"]:
            n = c["case"]
            check(miss, f"P6 d={d} {n} gain", c["max_gain_db_8hz"], "1 dB", abs(c["max_gain_db_8hz"]) <= 1.0)
            lim = 5.0 + 360.0 * 8.0 * d * 1e-3
            check(miss, f"P6 d={d} {n} lag", c["max_lag_deg_8hz"], f"{lim:.2f} deg", c["max_lag_deg_8hz"] <= lim)
            if n == "grounded":
                check(miss, f"P6 d={d} bandwidth", c["bw_3db_hz"], "25 Hz", c["bw_3db_hz"] >= 25.0)
    if cal is not None:
        runs = {r["encoder"]: r for r in cal["runs"]}
        ideal, fit = runs["ideal"], runs["calibrated"]
        for key, name in (("a1", "mean |a1|"), ("a2", "mean |a2|"), ("a3", "mean |a3|"),
                          ("a2_worst", "worst |a2|"), ("a3_worst", "worst |a3|"),
                          ("p4_rms_full", "P4")):
            r = abs(fit[key]) / abs(ideal[key]) if ideal[key] != 0 else float("inf")
            check(miss, f"CAL {name} x", r, "1.5", r <= 1.5)
    return miss


def targets(a):
    points = a.point if a.point else [""]
    parsed = []
    for p in points:
        extra = []
        for kv in filter(None, (s.strip() for s in p.split(","))):
            if "=" not in kv:
                raise UsageError(f"--point: '{kv}' is not KEY=VALUE")
            k, v = kv.split("=", 1)
            extra += ["--" + k, v]
        refused(a.sim, extra + ["--dump-params"])
        parsed.append((p or "defaults", extra))
    print("| point | targets missed (figure, target) |")
    print("|---|---|")
    for name, extra in parsed:
        o = run_sim(a.sim, extra)
        cal = run_sim(a.sim, CAL_ERROR + extra, "CAL")["CAL"] if a.cal else None
        miss = missed_targets(o, cal)
        print(f"| {name} | {len(miss)}: " + ("; ".join(miss) if miss else "none") + " |", flush=True)
    return 0


def main():
    ap = argparse.ArgumentParser(prog="trade_space.py", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("mode", choices=("margins", "targets"))
    ap.add_argument("--grid", help="margins: JSON object of design-tool keys and value lists")
    ap.add_argument("--point", action="append", help="targets: comma-separated KEY=VALUE list (repeatable)")
    ap.add_argument("--cal", action="store_true", help="targets: also run --protocol CAL")
    ap.add_argument("--sim", default=os.path.join(ROOT, "build/host/host_sim/fja_sim"))
    ap.add_argument("--design", default=os.path.join(ROOT, "build/host/tools/design/fja_design"))
    ap.add_argument("--jobs", type=int, default=2, help="tool runs at once (default 2)")
    a, rest = ap.parse_known_args()
    if rest:
        sys.stderr.write(f"trade_space.py: unknown option '{rest[0]}'\n")
        return 2
    if a.jobs < 1:
        sys.stderr.write("trade_space.py: --jobs must be at least 1\n")
        return 2
    tool = a.design if a.mode == "margins" else a.sim
    if not os.access(tool, os.X_OK):
        sys.stderr.write(f"trade_space.py: no {tool} (build the host preset)\n")
        return 2
    try:
        return margins(a) if a.mode == "margins" else targets(a)
    except UsageError as e:
        sys.stderr.write(f"trade_space.py: {e}\n")
        return 2
    except (RuntimeError, KeyError, StopIteration) as e:
        sys.stderr.write(f"trade_space.py: {e}\n")
        return 1


if __name__ == "__main__":
    sys.exit(main())
