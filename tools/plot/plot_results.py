#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""Plot the simulator's protocol results (P1-P5 of docs/protocols.md) as PNG figures.

Runs build/host/host_sim/fja_sim (build/dev/... when build/host does not exist)
--json --csv <tmp> (or reads a saved run with
--json FILE --csv DIR) and writes into the output directory (default
docs/figures of the repository):

  p1_impedance.png     Fig. 7 / Table I: tau_r against omega, fits a1 + a2 sgn(w) + a3 w
  p2_linearity.png     Fig. 8: tau_A against tau_des, and the deviation tau_A - tau_des
  p3_bode.png          Fig. 9: Bode plot of tau_A / tau_des per case
  p4_transparency.png  tau_A during the 1 Hz knee swing, no control and full controller
  p5_robustness.png    a2, a3 and grounded bandwidth per plant perturbation

and, from the design tool's report (build/.../tools/design/fja_design --json, run here with the
same parameters, or read with --design-json FILE; see plot_design.py):

  fig5_poles_zeros.png    Fig. 5: open-loop poles and zeros of tau_M -> E as I_H grows
  p3_bode_prediction.png  Fig. 9: the tool's linear Z_tau overlaid on the simulator's P3

Needs Debian's python3-matplotlib, hence /usr/bin/python3 in the shebang.

Exit status: 0 all figures written; 1 the simulator failed, its output could
not be read, or a figure could not be made (the others are still written);
2 bad arguments, simulator or input files missing; 3 matplotlib missing.
The design tool's exit statuses 3 ((17) fails) and 4 (a case unstable) are verdicts, not
failures: the report is plotted.
"""

import argparse
import csv
import json
import math
import os
import subprocess
import sys
import tempfile

EXIT_OK = 0
EXIT_FAIL = 1
EXIT_USAGE = 2
EXIT_NO_MPL = 3

HERE = os.path.dirname(os.path.abspath(__file__))
if HERE not in sys.path:
    sys.path.insert(0, HERE)
import plot_design  # noqa: E402  (the design tool's figures; shares PlotError and the case styles)

REPO = plot_design.REPO
# build/host is the "host" CMake preset's (the README's quick start); build/dev the working build.
DEFAULT_SIM = plot_design.default_binary("host_sim", "fja_sim")
DEFAULT_OUT = os.path.join(REPO, "docs", "figures")
DPI = 150

# Paper, Table I (same values as host_sim/sim_report.c): a1 [N m], a2 [N m], a3 [N m s/rad].
PAPER_P1 = {
    "none": (-1.509, 0.9572, 0.1414),
    "pd": (-9.534e-2, 1.040e-1, 1.614e-2),
    "full": (1.311e-2, 1.464e-3, -2.941e-4),
}
ROW_LABEL = {"none": "no control", "pd": "PD only (Fig. 4)", "full": "full controller (Fig. 6)"}
ROW_COLOR = {"none": "tab:red", "pd": "tab:orange", "full": "tab:blue"}
P3_CASES = plot_design.P3_CASES
CASE_LABEL = plot_design.CASE_LABEL
CASE_COLOR = plot_design.CASE_COLOR
CASE_MARKER = plot_design.CASE_MARKER
HUMAN_BAND_HZ = plot_design.HUMAN_BAND_HZ
PlotError = plot_design.PlotError


def err(msg):
    print("plot_results: error: " + msg, file=sys.stderr)


def warn(msg):
    print("plot_results: warning: " + msg, file=sys.stderr)


def import_matplotlib():
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        import numpy as np
    except ImportError as e:
        err("cannot import matplotlib/numpy (%s) with %s.\n"
            "  Install Debian's package:  sudo apt-get install python3-matplotlib\n"
            "  and run the script with /usr/bin/python3 (its shebang), not another python3 "
            "on PATH." % (e, sys.executable))
        sys.exit(EXIT_NO_MPL)
    plt.rcParams.update({
        "font.size": 10.5,
        "axes.titlesize": 11.5,
        "axes.labelsize": 10.5,
        "legend.fontsize": 9,
        "axes.grid": True,
        "grid.alpha": 0.35,
        "grid.linestyle": "-",
        "grid.linewidth": 0.6,
        "savefig.dpi": DPI,
    })
    return plt, np


# ----------------------------------------------------------------------------- input

def parse_json_lines(text, source):
    """One JSON object per protocol per line -> {"P1": {...}, ...}."""
    out = {}
    for n, line in enumerate(text.splitlines(), 1):
        line = line.strip()
        if not line:
            continue
        try:
            obj = json.loads(line)
        except ValueError as e:
            raise PlotError("%s line %d is not JSON (%s): %.60s" % (source, n, e, line))
        if not isinstance(obj, dict) or "protocol" not in obj:
            raise PlotError("%s line %d has no \"protocol\" key" % (source, n))
        out[obj["protocol"]] = obj
    if not out:
        raise PlotError("%s holds no protocol results" % source)
    return out


def read_csv(path):
    """Rows of a CSV file as dicts, or None if the file does not exist."""
    if not os.path.isfile(path):
        return None
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def num(v):
    """JSON/CSV value -> float (NaN for null / empty / unparsable)."""
    if v is None:
        return math.nan
    if isinstance(v, bool):
        return float(v)
    try:
        return float(v)
    except (TypeError, ValueError):
        return math.nan


def truthy(v):
    if isinstance(v, bool):
        return v
    return str(v).strip().lower() in ("1", "true", "yes")


def run_simulator(sim, sim_args, csv_dir):
    if not os.path.isfile(sim):
        err("simulator not found: %s\n  build it first (e.g. cmake --preset host && "
            "cmake --build --preset host, which gives build/host/host_sim/fja_sim) or pass "
            "--sim PATH" % sim)
        sys.exit(EXIT_USAGE)
    if not os.access(sim, os.X_OK):
        err("simulator is not executable: %s" % sim)
        sys.exit(EXIT_USAGE)
    cmd = [sim, "--json", "--csv", csv_dir] + list(sim_args)
    print("plot_results: running " + " ".join(cmd), file=sys.stderr)
    try:
        proc = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                              universal_newlines=True)
    except OSError as e:
        err("cannot run %s: %s" % (sim, e))
        sys.exit(EXIT_FAIL)
    if proc.stderr.strip():
        sys.stderr.write(proc.stderr)
    if proc.returncode == 2:
        err("the simulator rejected its arguments (exit 2): %s" % " ".join(cmd))
        sys.exit(EXIT_USAGE)
    return proc.returncode, proc.stdout


# ----------------------------------------------------------------------------- helpers

# One definition of the small helpers, shared with the design figures.
fmt = plot_design.fmt
footer = plot_design.footer
save = plot_design.save


def fit_curve(np, a, w_max):
    """Branches of a1 + a2 sgn(w) + a3 w for w<0 and w>0 (the jump at 0 left open)."""
    a1, a2, a3 = a
    wn = np.linspace(-w_max, -1e-9, 50)
    wp = np.linspace(1e-9, w_max, 50)
    return (wn, a1 - a2 + a3 * wn), (wp, a1 + a2 + a3 * wp)


def p1_points(data, csv_dir):
    """{control: (omega[], tau_r[])} from p1.csv, falling back to the JSON points."""
    rows = read_csv(os.path.join(csv_dir, "p1.csv")) if csv_dir else None
    pts = {}
    if rows:
        for r in rows:
            pts.setdefault(r["control"], ([], []))
            pts[r["control"]][0].append(num(r["omega_rad_s"]))
            pts[r["control"]][1].append(num(r["tau_r_nm"]))
    else:
        for row in data["rows"]:
            ps = row.get("points", [])
            pts[row["control"]] = ([num(p["omega"]) for p in ps], [num(p["tau_r"]) for p in ps])
    return pts


# ----------------------------------------------------------------------------- figures

def fig_p1(plt, np, res, csv_dir, out_dir, source):
    if "P1" not in res:
        raise PlotError("no P1 result in the JSON")
    data = res["P1"]
    fits = {r["control"]: (num(r["a1"]), num(r["a2"]), num(r["a3"])) for r in data["rows"]}
    faults = {r["control"]: r.get("fault", 0) for r in data["rows"]}
    pts = p1_points(data, csv_dir)
    if not pts:
        raise PlotError("no P1 points (p1.csv missing and no \"points\" in the JSON)")
    w_all = [abs(w) for c in pts for w in pts[c][0] if math.isfinite(w)]
    w_max = 1.1 * max(w_all) if w_all else 2.2

    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(13.5, 5.6))
    from matplotlib.lines import Line2D
    order = [c for c in ("none", "pd", "full") if c in fits or c in pts]
    handles = []
    for c in order:
        col = ROW_COLOR.get(c, "k")
        if c in pts:
            ax1.plot(pts[c][0], pts[c][1], ls="none", marker="o", ms=6, color=col)
        if c in fits and all(math.isfinite(v) for v in fits[c]):
            for x, y in fit_curve(np, fits[c], w_max):
                ax1.plot(x, y, "-", color=col, lw=1.6)
        if c in PAPER_P1 and c != "full":
            for x, y in fit_curve(np, PAPER_P1[c], w_max):
                ax1.plot(x, y, ":", color=col, lw=1.8, alpha=0.8)
        handles.append(Line2D([], [], color=col, marker="o", ls="-", label=ROW_LABEL.get(c, c)))
    handles += [Line2D([], [], color="k", marker="o", ls="none",
                       label=r"mean $\tau_r$ over 2 s (simulation)"),
                Line2D([], [], color="k", ls="-", label="least-squares fit (simulation)"),
                Line2D([], [], color="k", ls=":", lw=1.8, label="paper Table I fit")]
    ax1.axhline(0, color="0.3", lw=0.8)
    ax1.axvline(0, color="0.3", lw=0.8)
    ax1.set_xlabel(r"joint velocity $\omega$ [rad/s]")
    ax1.set_ylabel(r"resistive torque $\tau_r = -\tau_A$ [N m]")
    ax1.set_title("(a) P1 impedance: all rows")
    ax1.legend(handles=handles, loc="lower right", framealpha=0.92)
    lines = ["fit  $a_1 + a_2\\,\\mathrm{sgn}(\\omega) + a_3\\,\\omega$",
             "          a1 [N m]   a2 [N m]   a3 [N m s/rad]"]
    for c in ("none", "pd"):
        if c in fits:
            a = fits[c]
            p = PAPER_P1[c]
            lines.append("%-5s    % .4g   % .4g   % .4g" % (c, a[0], a[1], a[2]))
            lines.append("paper    % .4g   % .4g   % .4g" % p)
    ax1.text(0.02, 0.86, "\n".join(lines), transform=ax1.transAxes, va="top", ha="left",
             family="monospace", fontsize=8.3,
             bbox=dict(boxstyle="round", fc="white", ec="0.6", alpha=0.92))

    # (b) the full controller alone, in mN m.
    c = "full"
    col = ROW_COLOR[c]
    if c in pts:
        ax2.plot(pts[c][0], [1e3 * t for t in pts[c][1]], ls="none", marker="o", ms=7, color=col,
                 label="full controller: mean $\\tau_r$")
    if c in fits and all(math.isfinite(v) for v in fits[c]):
        for i, (x, y) in enumerate(fit_curve(np, fits[c], w_max)):
            ax2.plot(x, 1e3 * y, "-", color=col, lw=1.8,
                     label="fit (this work)" if i == 0 else None)
    floor = data.get("encoder_floor")
    if floor:
        fp = floor.get("points", [])
        ax2.plot([num(q["omega"]) for q in fp], [1e3 * num(q["tau_r"]) for q in fp], ls="none",
                 marker="x", ms=8, color="0.35",
                 label=r"encoder floor: $-k\,\langle\theta_{read} - \theta_h\rangle$")
        fa = (num(floor["a1"]), num(floor["a2"]), num(floor["a3"]))
        for i, (x, y) in enumerate(fit_curve(np, fa, w_max)):
            ax2.plot(x, 1e3 * y, "--", color="0.35", lw=1.4,
                     label="its fit (the 14-bit reading alone)" if i == 0 else None)
    ax2.axhline(0, color="0.3", lw=0.8)
    ax2.axvline(0, color="0.3", lw=0.8)
    ax2.set_xlabel(r"joint velocity $\omega$ [rad/s]")
    ax2.set_ylabel(r"resistive torque $\tau_r$ [mN m]  ($10^{-3}$ N m)")
    ax2.set_title("(b) full controller alone, zoomed (note the mN m scale)")
    ax2.legend(loc="lower right", framealpha=0.92)
    if c in fits:
        a = fits[c]
        p = PAPER_P1[c]
        fl = "" if not floor else ("floor    % .3e  % .3e  % .3e\n"
                                   % (num(floor["a1"]), num(floor["a2"]), num(floor["a3"])))
        txt = ("          a1 [N m]    a2 [N m]    a3 [N m s/rad]\n"
               "full     % .3e  % .3e  % .3e\n"
               "%s"
               "paper    % .3e  % .3e  % .3e\n"
               "|a2| vs paper: %s x smaller;  |a3|: %s x smaller%s"
               % (a[0], a[1], a[2], fl, p[0], p[1], p[2],
                  fmt(abs(p[1] / a[1]) if a[1] else math.nan, 2),
                  fmt(abs(p[2] / a[2]) if a[2] else math.nan, 2),
                  "" if not faults.get(c) else "\nFAULT 0x%x" % faults[c]))
        ax2.text(0.02, 0.98, txt, transform=ax2.transAxes, va="top", ha="left",
                 family="monospace", fontsize=8.3,
                 bbox=dict(boxstyle="round", fc="white", ec="0.6", alpha=0.92))
        # headroom so the box does not cover the points
        lo, hi = ax2.get_ylim()
        ax2.set_ylim(lo, hi + 0.55 * (hi - lo))
    fig.suptitle("P1 impedance (Table I, Fig. 7): joint driven at constant $\\omega$, "
                 "desired torque 0", fontsize=12.5)
    fig.tight_layout(rect=(0, 0.02, 1, 0.95))
    footer(fig, source)
    return save(fig, plt, out_dir, "p1_impedance.png")


def fig_p2(plt, np, res, csv_dir, out_dir, source):
    if "P2" not in res:
        raise PlotError("no P2 result in the JSON")
    data = res["P2"]
    rows = read_csv(os.path.join(csv_dir, "p2.csv")) if csv_dir else None
    if rows:
        td = [num(r["tau_des_nm"]) for r in rows]
        ta = [num(r["tau_a_nm"]) for r in rows]
    else:
        holds = data.get("holds", [])
        td = [num(h["tau_des"]) for h in holds]
        ta = [num(h["tau_a"]) for h in holds]
    if not td:
        raise PlotError("no P2 holds (p2.csv missing and no \"holds\" in the JSON)")
    slope, offset = num(data.get("slope")), num(data.get("offset"))
    td_a = np.array(td)
    dev = 1e3 * (np.array(ta) - td_a)

    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(13, 5.3))
    lim = 1.1 * max(abs(v) for v in td)
    ax1.plot([-lim, lim], [-lim, lim], "-", color="0.55", lw=1.2,
             label=r"identity $\tau_A = \tau_{des}$")
    ax1.plot(td, ta, "o", color="tab:blue", ms=7, label=r"mean $\tau_A$, last 0.5 s of each hold")
    ax1.set_xlim(-lim, lim)
    ax1.set_ylim(-lim, lim)
    ax1.set_aspect("equal")
    ax1.set_xlabel(r"desired torque $\tau_{des}$ [N m]")
    ax1.set_ylabel(r"actuator torque $\tau_A$ [N m]")
    ax1.set_title("(a) torque tracking, grounded joint")
    ax1.legend(loc="upper left")
    ax1.text(0.97, 0.03,
             "slope      %s\noffset     %s N m\nmax |dev|  %s N m\nR$^2$         %s"
             % (fmt(slope, 7), fmt(offset, 3), fmt(num(data.get("max_dev")), 3),
                ("%.9f" % num(data.get("r2"))) if math.isfinite(num(data.get("r2"))) else "n/a"),
             transform=ax1.transAxes, ha="right", va="bottom", multialignment="left",
             family="monospace", fontsize=9,
             bbox=dict(boxstyle="round", fc="white", ec="0.6"))

    ax2.axhline(0, color="0.3", lw=0.9)
    ax2.vlines(td, 0, dev, color="tab:blue", lw=2)
    ax2.plot(td, dev, "o", color="tab:blue", ms=7, label=r"$\tau_A - \tau_{des}$")
    if math.isfinite(slope) and math.isfinite(offset):
        x = np.linspace(-lim, lim, 2)
        ax2.plot(x, 1e3 * ((slope - 1.0) * x + offset), "--", color="tab:red", lw=1.3,
                 label="fitted line minus identity")
    ax2.set_xlim(-lim, lim)
    m = max(np.max(np.abs(dev)), 1e-6)
    ax2.set_ylim(-1.6 * m, 1.6 * m)
    ax2.set_xlabel(r"desired torque $\tau_{des}$ [N m]")
    ax2.set_ylabel(r"deviation $\tau_A - \tau_{des}$ [mN m]  ($10^{-3}$ N m)")
    ax2.set_title("(b) deviation from the identity line")
    ax2.legend(loc="upper left")
    fig.suptitle("P2 linearity (Fig. 8): desired torque held at -20 ... +20 N m for 1 s each",
                 fontsize=12.5)
    fig.tight_layout(rect=(0, 0.02, 1, 0.95))
    footer(fig, source)
    return save(fig, plt, out_dir, "p2_linearity.png")


def p3_points(case, csv_dir):
    """(f[], gain_db[], phase_deg[], clipped[]) for one P3 case."""
    rows = read_csv(os.path.join(csv_dir, "p3_%s.csv" % case["case"])) if csv_dir else None
    if rows:
        return ([num(r["f_hz"]) for r in rows], [num(r["gain_db"]) for r in rows],
                [num(r["phase_deg"]) for r in rows], [truthy(r.get("clipped", 0)) for r in rows])
    ps = case.get("points", [])
    return ([num(p["f"]) for p in ps], [num(p["gain_db"]) for p in ps],
            [num(p["phase_deg"]) for p in ps], [truthy(p.get("clipped", False)) for p in ps])


def fig_p3(plt, np, res, csv_dir, out_dir, source):
    if "P3" not in res:
        raise PlotError("no P3 result in the JSON")
    cases = res["P3"].get("cases", [])
    if not cases:
        raise PlotError("P3 result has no cases")
    known = {c["case"]: c for c in cases}
    order = [n for n in P3_CASES if n in known] + [n for n in known if n not in P3_CASES]

    fig, (axm, axp) = plt.subplots(2, 1, figsize=(11.5, 9.4), sharex=True,
                                   gridspec_kw=dict(height_ratios=[1.15, 1]))
    f_lo, f_hi = math.inf, 0.0
    for ax in (axm, axp):
        ax.axvspan(0.0, HUMAN_BAND_HZ, color="gold", alpha=0.13, lw=0,
                   label="human-motion band (<= 8 Hz)" if ax is axm else None)
    axm.axhspan(-1.0, 1.0, color="tab:green", alpha=0.06, lw=0, label="+-1 dB")
    axm.axhspan(-0.5, 0.5, color="tab:green", alpha=0.12, lw=0, label="+-0.5 dB")
    axm.axhline(-3.0, color="0.35", ls="--", lw=1.0, label="-3 dB")
    axm.axhline(0.0, color="0.3", lw=0.8)
    axp.axhline(0.0, color="0.3", lw=0.8)

    sat_formula = math.nan
    any_clipped = False
    sat_marks = []
    case_handles = []
    for name in order:
        case = known[name]
        f, g, ph, clip = p3_points(case, csv_dir)
        if not f:
            warn("P3 case %s has no points" % name)
            continue
        f_lo, f_hi = min(f_lo, min(f)), max(f_hi, max(f))
        col = CASE_COLOR.get(name, "k")
        mk = CASE_MARKER.get(name, "o")
        bw = num(case.get("bw_3db_hz"))
        bw_txt = ("> %s" % fmt(bw, 3)) if truthy(case.get("bw_3db_beyond_grid", False)) \
            else fmt(bw, 3)
        lab = ("%s: |gain| <= %s dB, lag <= %s deg (<= 8 Hz); -3 dB bw %s Hz"
               % (CASE_LABEL.get(name, name), fmt(num(case.get("max_gain_db_8hz")), 3),
                  fmt(num(case.get("max_lag_deg_8hz")), 3), bw_txt))
        if case.get("fault"):
            lab += "  FAULT 0x%x" % case["fault"]
        axm.plot(f, g, "-", color=col, lw=1.5)
        axp.plot(f, ph, "-", color=col, lw=1.5)
        case_handles.append(plt.matplotlib.lines.Line2D([], [], color=col, marker=mk, ms=5,
                                                        label=lab))
        fc = [col if not c else "white" for c in clip]
        axm.scatter(f, g, marker=mk, s=22, facecolors=fc, edgecolors=col, linewidths=1.1, zorder=3)
        axp.scatter(f, ph, marker=mk, s=22, facecolors=fc, edgecolors=col, linewidths=1.1,
                    zorder=3)
        any_clipped = any_clipped or any(clip)
        sl = num(case.get("sat_limit_hz"))
        if math.isfinite(sl):
            sat_marks.append((name, sl, col, mk))
        sf = num(case.get("sat_formula_hz"))
        if math.isfinite(sf):
            sat_formula = sf

    if any_clipped:
        axm.scatter([], [], marker="o", s=22, facecolors="white", edgecolors="0.3",
                    label="hollow marker: current limit reached in the window")
    # current-limit frequency (sat_limit_hz: first clipped grid point) per case: a dotted line
    # and a labelled triangle on top; cases sharing a frequency share one label.
    groups = {}
    for name, sl, col, mk in sat_marks:
        groups.setdefault(round(sl, 6), []).append((name, col))
    for i, (sl, members) in enumerate(sorted(groups.items())):
        for j, (name, col) in enumerate(members):
            for ax in (axm, axp):
                ax.axvline(sl, color=col, ls=":", lw=1.4)
            axm.plot([sl], [1.0], marker="v", color=col, ms=9 - 3 * j,
                     transform=axm.get_xaxis_transform(), clip_on=False, zorder=5 + j)
        names = ", ".join(n for n, _ in members)
        right = sl > 10.0
        axm.annotate("current limit from %s Hz: %s" % (fmt(sl, 3), names), xy=(sl, 1.0),
                     xycoords=("data", "axes fraction"),
                     xytext=(-5 if right else 5, -8 - 13 * (i % 3)), textcoords="offset points",
                     fontsize=8, color=members[0][1], ha="right" if right else "left", va="top",
                     bbox=dict(boxstyle="round,pad=0.15", fc="white", ec="none", alpha=0.8))
    if math.isfinite(sat_formula):
        for ax in (axm, axp):
            ax.axvline(sat_formula, color="k", ls="-.", lw=1.0, alpha=0.7,
                       label=(r"physical limit $\sqrt{\tau_{max} k / (I_M A)}$ = %s Hz"
                              % fmt(sat_formula, 4)) if ax is axm else None)

    axm.set_xscale("log")
    if math.isfinite(f_lo):
        axm.set_xlim(f_lo / 1.12, f_hi * 1.12)
    ticks = [t for t in (0.5, 1, 2, 5, 10, 20, 50) if f_lo / 1.12 <= t <= f_hi * 1.12]
    axp.set_xticks(ticks)
    ylo, yhi = axm.get_ylim()
    axm.set_ylim(min(ylo, -3.6) - 1.6, max(yhi, 1.6) + 1.4)
    axm.set_ylabel(r"magnitude of $\tau_A / \tau_{des}$ [dB]")
    axm.set_title("P3 frequency response (Fig. 9): $\\tau_{des}$ = 1 N m sin(2$\\pi$ f t), "
                  "markers = grid points")
    axm.legend(loc="lower left", fontsize=8, framealpha=0.93, ncol=2)
    axp.set_ylabel(r"phase of $\tau_A / \tau_{des}$ [deg]")
    axp.set_xlabel("frequency f [Hz] (log)")
    axp.xaxis.set_major_formatter(plt.matplotlib.ticker.FuncFormatter(lambda v, _: "%g" % v))
    axp.xaxis.set_minor_formatter(plt.matplotlib.ticker.NullFormatter())
    axp.legend(handles=case_handles, loc="lower left", fontsize=8.5, framealpha=0.93,
               title="case: figures up to 8 Hz; -3 dB bandwidth", title_fontsize=8.5)
    for ax in (axm, axp):
        ax.grid(True, which="major", alpha=0.4)
        ax.grid(True, which="minor", alpha=0.15)
    fig.tight_layout(rect=(0, 0.02, 1, 1))
    footer(fig, source)
    return save(fig, plt, out_dir, "p3_bode.png")


def fig_p4(plt, np, res, csv_dir, out_dir, source):
    rows = read_csv(os.path.join(csv_dir, "p4.csv")) if csv_dir else None
    if not rows:
        raise PlotError("p4.csv missing in %s (the P4 time series is only in the CSV)" % csv_dir)
    series = {}
    for r in rows:
        s = series.setdefault(r["control"], ([], [], []))
        s[0].append(num(r["t_s"]))
        s[1].append(num(r["theta_h_rad"]))
        s[2].append(num(r["tau_a_nm"]))
    data = res.get("P4", {})
    rms = {"none": num(data.get("rms_none")), "full": num(data.get("rms_full"))}
    order = [c for c in ("none", "full") if c in series] + \
        [c for c in series if c not in ("none", "full")]

    fig, axes = plt.subplots(len(order), 1, figsize=(11.5, 3.4 * len(order) + 0.8), sharex=True)
    if len(order) == 1:
        axes = [axes]
    for ax, c in zip(axes, order):
        t, th, tau = (np.array(v) for v in series[c])
        col = ROW_COLOR.get(c, "k")
        r = rms.get(c, math.nan)
        if not math.isfinite(r):
            r = float(np.sqrt(np.mean(tau ** 2)))
        ax.plot(t, tau, "-", color=col, lw=1.3, label=r"$\tau_A$")
        ax.axhline(r, color=col, ls="--", lw=0.9, alpha=0.8)
        ax.axhline(-r, color=col, ls="--", lw=0.9, alpha=0.8, label="+-RMS = %s N m" % fmt(r, 4))
        ax.set_ylabel(r"$\tau_A$ [N m]")
        m = float(np.max(np.abs(tau))) or 1.0
        ax.set_ylim(-1.45 * m, 1.45 * m)
        ax2 = ax.twinx()
        ax2.plot(t, th, "-", color="0.5", lw=1.0, alpha=0.7, label=r"joint angle $\theta_H$")
        ax2.set_ylabel(r"$\theta_H$ [rad]", color="0.4")
        ax2.tick_params(axis="y", colors="0.4")
        ax2.set_ylim(-1.45 * 0.5 / 0.9, 1.45 * 0.5 / 0.9)
        ax2.grid(False)
        h1, l1 = ax.get_legend_handles_labels()
        h2, l2 = ax2.get_legend_handles_labels()
        ax.legend(h1 + h2, l1 + l2, loc="upper right", ncol=3, fontsize=8.5, framealpha=0.93)
        ax.set_title("%s: RMS $\\tau_A$ = %s N m" % (ROW_LABEL.get(c, c), fmt(r, 4)))
    if math.isfinite(rms["none"]) and math.isfinite(rms["full"]) and rms["none"] > 0:
        ratio = rms["full"] / rms["none"]
        fig.suptitle("P4 transparency: joint follows $\\theta_H$ = 0.5 rad sin(2$\\pi$ 1 Hz t), "
                     "desired torque 0; window %g-%g s (first 2 s discarded)\n"
                     "RMS full / none = %s  (%.0fx smaller; note the different torque scales)"
                     % (min(series[order[0]][0]), max(series[order[0]][0]) + 0.001,
                        fmt(ratio, 3), 1.0 / ratio), fontsize=11.5)
    axes[-1].set_xlabel("time t [s]")
    fig.tight_layout(rect=(0, 0.02, 1, 1))
    footer(fig, source)
    return save(fig, plt, out_dir, "p4_transparency.png")


def fig_p5(plt, np, res, csv_dir, out_dir, source):
    if "P5" not in res:
        raise PlotError("no P5 result in the JSON")
    runs = res["P5"].get("runs", [])
    if not runs:
        raise PlotError("P5 result has no runs")
    names = [r["perturbation"] for r in runs]
    stable = [truthy(r.get("stable", False)) for r in runs]
    x = np.arange(len(runs))
    nominal = next((r for r in runs if r["perturbation"] == "nominal"), None)

    fig, axes = plt.subplots(3, 1, figsize=(11.5, 11), sharex=True)
    specs = [("a2", r"$|a_2|$ [N m] (log)", "Coulomb-like term $a_2$", PAPER_P1["full"][1]),
             ("a3", r"$|a_3|$ [N m s/rad] (log)", "viscous term $a_3$", PAPER_P1["full"][2])]
    for ax, (key, ylab, title, paper) in zip(axes[:2], specs):
        vals = [num(r.get(key)) for r in runs]
        mags = [abs(v) if math.isfinite(v) and v != 0 else math.nan for v in vals]
        colors = ["tab:blue" if s else "tab:red" for s in stable]
        hatches = ["//" if (math.isfinite(v) and v < 0) else "" for v in vals]
        bars = ax.bar(x, [m if math.isfinite(m) else 0 for m in mags], color=colors,
                      edgecolor="k", lw=0.6, width=0.65)
        for b, h in zip(bars, hatches):
            b.set_hatch(h)
        ax.set_yscale("log")
        finite = [m for m in mags if math.isfinite(m)] + [abs(paper)]
        ax.set_ylim(min(finite) / 4, max(finite) * 6)
        for xi, m, v in zip(x, mags, vals):
            ax.annotate(fmt(v, 3) if math.isfinite(v) else "n/a",
                        xy=(xi, m if math.isfinite(m) else ax.get_ylim()[0]),
                        xytext=(0, 3), textcoords="offset points", ha="center", va="bottom",
                        fontsize=7.5, rotation=0)
        if nominal is not None and math.isfinite(num(nominal.get(key))):
            ax.axhline(abs(num(nominal[key])), color="tab:blue", ls="--", lw=1,
                       label="nominal plant: %s" % fmt(num(nominal[key]), 3))
        ax.axhline(abs(paper), color="tab:red", ls=":", lw=1.5,
                   label="paper Table I, proposed controller: %s%s"
                   % (fmt(paper, 4), " (magnitude drawn)" if paper < 0 else ""))
        if any(math.isfinite(v) and v < 0 for v in vals):
            ax.bar([0], [0], color="w", edgecolor="k", hatch="//", label="negative value")
        ax.set_ylabel(ylab)
        ax.set_title("P1 fit of the full controller: %s" % title)
        ax.legend(loc="upper right", fontsize=8.5, framealpha=0.93)
        ax.grid(True, which="minor", axis="y", alpha=0.15)

    ax = axes[2]
    bw = [num(r.get("bw_3db_hz")) for r in runs]
    beyond = [truthy(r.get("bw_3db_beyond_grid", False)) for r in runs]
    colors = ["tab:green" if s else "tab:red" for s in stable]
    bars = ax.bar(x, [b if math.isfinite(b) else 0 for b in bw], color=colors, edgecolor="k",
                  lw=0.6, width=0.65)
    for b, bey in zip(bars, beyond):
        if bey:
            b.set_hatch("..")
    for xi, b, bey in zip(x, bw, beyond):
        ax.annotate(("> %s" if bey and math.isfinite(b) else "%s") % fmt(b, 3),
                    xy=(xi, b if math.isfinite(b) else 0),
                    xytext=(0, 3), textcoords="offset points", ha="center", va="bottom",
                    fontsize=8)
    ax.axhline(HUMAN_BAND_HZ, color="0.3", ls="--", lw=1, label="8 Hz (human motion)")
    if nominal is not None and math.isfinite(num(nominal.get("bw_3db_hz"))):
        ax.axhline(num(nominal["bw_3db_hz"]), color="tab:green", ls="--", lw=1,
                   label="nominal: %s Hz" % fmt(num(nominal["bw_3db_hz"]), 3))
    if any(beyond):
        ax.bar([0], [0], color="w", edgecolor="k", hatch="..",
               label="gain never fell below -3 dB on the grid (bw beyond top)")
    finite = [b for b in bw if math.isfinite(b)]
    ax.set_ylim(0, 1.5 * max(finite + [HUMAN_BAND_HZ]))
    ax.set_ylabel("-3 dB bandwidth [Hz]")
    ax.set_title("P3, grounded joint: -3 dB bandwidth")
    ax.legend(loc="upper center", fontsize=8.5, framealpha=0.93, ncol=3)
    ax.set_xticks(x)
    ax.set_xticklabels(["%s%s" % (n, "" if s else "\nUNSTABLE") for n, s in zip(names, stable)],
                       rotation=0)
    for lbl, s in zip(ax.get_xticklabels(), stable):
        if not s:
            lbl.set_color("tab:red")
            lbl.set_fontweight("bold")
    ax.set_xlabel("plant perturbation (controller keeps its nominal values)")
    n_st = sum(stable)
    fig.suptitle("P5 robustness: %d of %d runs stable (red bars: unstable)"
                 % (n_st, len(runs)), fontsize=12.5)
    fig.tight_layout(rect=(0, 0.02, 1, 0.97))
    footer(fig, source)
    return save(fig, plt, out_dir, "p5_robustness.png")


def run_figure(what, job):
    """Run one figure job and print the path it wrote; False, after saying why, if it failed."""
    try:
        print(job())
        return True
    except PlotError as e:
        err("%s: %s" % (what, e))
    except (KeyError, ValueError, TypeError, IndexError) as e:
        err("%s: unexpected data (%s: %s)" % (what, type(e).__name__, e))
    except OSError as e:
        err("%s: cannot write: %s" % (what, e))
    return False


def design_figures(plt, np, args, sim_args, res, csv_dir, sim_source):
    """Fig. 5 and the Fig. 9 prediction overlay from the design tool's report."""
    try:
        if args.design_json is not None:
            rep = plot_design.read_design_json(args.design_json)
            dsrc = "design: %s" % args.design_json
        else:
            dargs = plot_design.design_args_from_sim_args(sim_args)
            rep = plot_design.run_design(args.design, dargs, args.sweep)
            dsrc = "design: %s --json --sweep %d%s" % (
                os.path.relpath(args.design, REPO) if args.design.startswith(REPO)
                else args.design, args.sweep, (" " + " ".join(dargs)) if dargs else "")
    except PlotError as e:
        err("design figures: %s" % e)
        return EXIT_FAIL
    status = EXIT_OK
    jobs = [("Fig. 5", lambda: plot_design.fig_fig5(plt, np, rep, args.out, dsrc))]
    if "P3" in res:
        cases = {c["case"]: c for c in res["P3"].get("cases", [])}
        jobs.append(("Fig. 9 overlay", lambda: plot_design.fig_p3_prediction(
            plt, np, rep, cases, {n: p3_points(c, csv_dir) for n, c in cases.items()},
            args.out, dsrc + "; " + sim_source)))
    else:
        err("Fig. 9 overlay: no P3 result in the simulator's JSON")
        status = EXIT_FAIL
    for what, job in jobs:
        if not run_figure(what, job):
            status = EXIT_FAIL
    return status


FIGURES = [("P1", fig_p1), ("P2", fig_p2), ("P3", fig_p3), ("P4", fig_p4), ("P5", fig_p5)]


# ----------------------------------------------------------------------------- main

def main(argv):
    sim_args = []
    if "--" in argv:
        i = argv.index("--")
        argv, sim_args = argv[:i], argv[i + 1:]
    ap = argparse.ArgumentParser(
        prog="plot_results.py",
        description="Plot the fja_sim protocol results (P1-P5) as PNG figures.",
        epilog="Arguments after '--' are passed to the simulator, e.g. "
               "'plot_results.py --out /tmp/f -- --delay 1'; they are also given to the design "
               "tool (parameter keys are common; --delay N becomes --delay_ticks N; --protocol, "
               "noise and seed are dropped). Exit status: 0 ok, 1 simulator, design tool or "
               "figure failed, 2 bad arguments / missing files, 3 matplotlib missing.")
    ap.add_argument("--sim", default=DEFAULT_SIM,
                    help="simulator binary (default: %(default)s)")
    ap.add_argument("--out", default=DEFAULT_OUT,
                    help="output directory for the PNGs (default: %(default)s)")
    ap.add_argument("--json", metavar="FILE",
                    help="read saved 'fja_sim --json' output instead of running the simulator "
                         "('-' for stdin); needs --csv")
    ap.add_argument("--csv", metavar="DIR",
                    help="directory written by 'fja_sim --csv DIR' (with --json)")
    ap.add_argument("--design", default=plot_design.DEFAULT_DESIGN,
                    help="design tool binary for Fig. 5 and the Fig. 9 prediction "
                         "(default: %(default)s)")
    ap.add_argument("--design-json", metavar="FILE",
                    help="read a saved 'fja_design --json --sweep N' report instead of running "
                         "the design tool")
    ap.add_argument("--sweep", type=int, default=plot_design.DEFAULT_SWEEP,
                    help="I_H sweep points asked of the design tool (default: %(default)s)")
    ap.add_argument("--no-design", action="store_true",
                    help="only the simulator's five figures (no design tool)")
    args = ap.parse_args(argv)
    if args.sweep < 2:
        err("--sweep must be at least 2")
        return EXIT_USAGE
    if args.design_json is not None and not os.path.isfile(args.design_json):
        err("design report not found: %s" % args.design_json)
        return EXIT_USAGE
    if args.design_json is None and not args.no_design and not os.path.isfile(args.design):
        err("design tool not found: %s\n  build it (cmake --build --preset host), pass --design "
            "PATH or --design-json FILE, or use --no-design" % args.design)
        return EXIT_USAGE

    if (args.json is None) != (args.csv is None):
        ap.print_usage(sys.stderr)
        err("--json FILE and --csv DIR go together (P4 is only in the CSV, the fits only in "
            "the JSON)")
        return EXIT_USAGE
    if args.json is not None and sim_args:
        err("simulator arguments after '--' make no sense with --json/--csv")
        return EXIT_USAGE

    if args.json is not None:
        if args.json != "-" and not os.path.isfile(args.json):
            err("JSON file not found: %s" % args.json)
            return EXIT_USAGE
        if not os.path.isdir(args.csv):
            err("CSV directory not found: %s" % args.csv)
            return EXIT_USAGE

    plt, np = import_matplotlib()

    try:
        os.makedirs(args.out, exist_ok=True)
    except OSError as e:
        err("cannot create output directory %s: %s" % (args.out, e))
        return EXIT_FAIL

    status = EXIT_OK
    tmp = None
    try:
        if args.json is not None:
            csv_dir = args.csv
            text = sys.stdin.read() if args.json == "-" else open(args.json).read()
            source = "data: %s, %s" % (args.json, args.csv)
        else:
            tmp = tempfile.TemporaryDirectory(prefix="fja_plot_")
            csv_dir = tmp.name
            rc, text = run_simulator(args.sim, sim_args, csv_dir)
            if rc != 0:
                err("the simulator exited with status %d; plotting what it wrote" % rc)
                status = EXIT_FAIL
            source = "data: %s%s" % (os.path.relpath(args.sim, REPO) if
                                     args.sim.startswith(REPO) else args.sim,
                                     (" " + " ".join(sim_args)) if sim_args else
                                     " (default parameters)")
        try:
            res = parse_json_lines(text, args.json or "simulator output")
        except PlotError as e:
            err(str(e))
            return EXIT_FAIL

        for proto, fn in FIGURES:
            if not run_figure("%s figure" % proto,
                              lambda: fn(plt, np, res, csv_dir, args.out, source)):
                status = EXIT_FAIL
        if not args.no_design:
            if design_figures(plt, np, args, sim_args, res, csv_dir, source) != EXIT_OK:
                status = EXIT_FAIL
    finally:
        if tmp is not None:
            tmp.cleanup()
    return status


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
