#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""Figures from the design tool's report (tools/design, `fja_design --json`).

  fig5_poles_zeros.png     Fig. 5: poles and zeros of the continuous open loop tau_M -> E
                           (no controller) as I_H grows, from the tool's I_H sweep, with the
                           cases (a) ankle_f, (b) knee_f, (c) knee_m, (d) grounded
  p3_bode_prediction.png   Fig. 9 with the tool's linear prediction of Z_tau = tau_A/tau_des
                           overlaid on the simulator's measured P3 points, per case

plot_results.py calls this module by default (so that one command makes every figure). Alone:

  tools/plot/plot_design.py                               # runs fja_design, writes Fig. 5 only
  tools/plot/plot_design.py --design-json d.json --json results.json --csv run/   # both figures

Needs Debian's python3-matplotlib, hence /usr/bin/python3 in the shebang.
Exit status: 0 figures written; 1 the design tool or a figure failed; 2 bad arguments or
missing files; 3 matplotlib missing.
"""

import argparse
import json
import math
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.abspath(os.path.join(HERE, "..", ".."))
# The README's quick start builds the "host" preset into build/host; build/dev is the working build.
BUILD_DIRS = ("host", "dev")


def default_binary(*rel):
    cands = [os.path.join(REPO, "build", d, *rel) for d in BUILD_DIRS]
    return next((p for p in cands if os.path.isfile(p)), cands[-1])


DEFAULT_DESIGN = default_binary("tools", "design", "fja_design")
DEFAULT_SWEEP = 61          # I_H points (1e-3 .. 1e3 kg m^2): 10 per decade
DESIGN_OK_CODES = (0, 3, 4)  # 3: (17) fails somewhere, 4: a case unstable -- both are verdicts
DPI = 150
HUMAN_BAND_HZ = 8.0

P3_CASES = ["grounded", "ankle_f", "knee_f", "knee_m"]
CASE_LABEL = {
    "grounded": "grounded joint",
    "ankle_f": "ankle, 50th pct. female",
    "knee_f": "knee, 50th pct. female",
    "knee_m": "knee, 50th pct. male",
}
CASE_COLOR = {"grounded": "tab:blue", "ankle_f": "tab:green", "knee_f": "tab:orange",
              "knee_m": "tab:purple"}
CASE_MARKER = {"grounded": "o", "ankle_f": "s", "knee_f": "^", "knee_m": "D"}
# docs/protocols.md, human joint models (the same values as host_sim/sim_params.c): I_H, C_H, m g l.
HUMAN_CASES = [("a", "ankle_f", 0.0089, 0.20, 0.69),
               ("b", "knee_f", 0.376, 0.30, 10.5),
               ("c", "knee_m", 0.512, 0.35, 13.2),
               ("d", "grounded", math.inf, None, None)]


class PlotError(Exception):
    """A figure could not be made from the data at hand."""


def err(msg):
    print("plot_design: error: " + msg, file=sys.stderr)


def warn(msg):
    print("plot_design: warning: " + msg, file=sys.stderr)


def num(v):
    if v is None or isinstance(v, (list, dict)):
        return math.nan
    try:
        return float(v)
    except (TypeError, ValueError):
        return math.nan


def fmt(v, digits=4):
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "n/a"
    return "%.*g" % (digits, v)


def footer(fig, source):
    fig.text(0.995, 0.003, source, ha="right", va="bottom", fontsize=7, color="0.45")


def save(fig, plt, out_dir, name):
    path = os.path.join(out_dir, name)
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return path


# ----------------------------------------------------------------------------- the tool

SIM_ONLY_WITH_VALUE = ("--protocol", "--csv", "--noise-motor", "--noise-joint", "--seed",
                       "--noise_motor", "--noise_joint")
SIM_ONLY_FLAGS = ("--json", "--dump-params", "--dump_params")


def design_args_from_sim_args(sim_args):
    """fja_sim arguments -> the fja_design arguments of the same parameter set.

    Parameter keys (--KEY V, --KEY=V, --set K=V, --params F) are common to both tools;
    --delay N is fja_sim's short form of --delay_ticks N; --protocol, --csv, the sensor noise
    and the seed mean nothing to the linear, noise-free model and are dropped."""
    out, i = [], 0
    while i < len(sim_args):
        a = sim_args[i]
        key = a.split("=", 1)[0]
        if key in SIM_ONLY_FLAGS:
            i += 1
            continue
        if key in SIM_ONLY_WITH_VALUE:
            i += 1 if "=" in a else 2
            continue
        if key == "--delay":
            out += (["--delay_ticks=" + a.split("=", 1)[1]] if "=" in a
                    else ["--delay_ticks"] + sim_args[i + 1:i + 2])
            i += 1 if "=" in a else 2
            continue
        out.append(a)
        i += 1
    return out


def run_design(tool, args, sweep):
    """Run 'fja_design --json --sweep N args' -> the report as a dict (raises PlotError)."""
    if not os.path.isfile(tool):
        raise PlotError("design tool not found: %s (build it: cmake --build --preset host, or "
                        "pass --design PATH)" % tool)
    cmd = [tool, "--json", "--sweep", str(sweep)] + list(args)
    print("plot_design: running " + " ".join(cmd), file=sys.stderr)
    try:
        proc = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                              universal_newlines=True)
    except OSError as e:
        raise PlotError("cannot run %s: %s" % (tool, e))
    if proc.returncode not in DESIGN_OK_CODES:
        raise PlotError("the design tool exited with status %d (1: no design, 2: bad "
                        "arguments): %s%s" % (proc.returncode, " ".join(cmd),
                                              ("\n" + proc.stderr.strip()) if proc.stderr.strip()
                                              else ""))
    try:
        rep = json.loads(proc.stdout)
    except ValueError as e:
        raise PlotError("the design tool's output is not JSON (%s)" % e)
    return rep


def read_design_json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        raise PlotError("cannot read the design report %s: %s" % (path, e))


# ----------------------------------------------------------------------------- Fig. 5

def open_loop_pz(np, im, cm, k, ih, ch, mgl):
    """Poles and zeros of tau_M -> E = alpha P, from (3) and (6)/(7) (sin theta ~ theta):

        E/tau_M = (I_H s^2 + C_H s + mgl) /
                  ((I_M s^2 + C_M s)(I_H s^2 + C_H s + k + mgl) + k (I_H s^2 + C_H s + mgl))

    and (8) 1/(I_M s^2 + C_M s + k) for the grounded joint (I_H -> inf)."""
    if not math.isfinite(ih):
        return np.roots([im, cm, k]), np.array([], dtype=complex)
    hum = np.array([ih, ch, mgl])
    den = np.polyadd(np.polymul([im, cm, 0.0], np.polyadd(hum, [k])), k * hum)
    return np.roots(den), np.roots(hum)


def split_pairs(np, poles):
    """Upper-half-plane poles -> (motor-spring pole, lightly damped 'human' pole) by |s|."""
    up = sorted([p for p in poles if p.imag >= -1e-12], key=abs)
    if len(up) < 2:
        return (up[-1] if up else complex(math.nan, math.nan)), complex(math.nan, math.nan)
    return up[-1], up[0]


def fig_fig5(plt, np, rep, out_dir, source):
    sweep = rep.get("sweep") or []
    if not sweep:
        raise PlotError("the design report has no I_H sweep (run fja_design with --sweep N > 0)")
    nom = rep.get("nominal", {})
    im, cm, k = num(nom.get("inertia")), num(nom.get("damping")), num(nom.get("stiffness"))
    if not all(math.isfinite(v) and v > 0 for v in (im, cm, k)):
        raise PlotError("the design report has no nominal I_M, C_M, k")

    ih = np.array([num(s["ih"]) for s in sweep])
    hi_p, lo_p, zer = [], [], []
    for s in sweep:
        poles = [complex(p[0], p[1]) for p in s["poles"]]
        zeros = [complex(z[0], z[1]) for z in s["zeros"]]
        a, b = split_pairs(np, poles)
        hi_p.append(a)
        lo_p.append(b)
        zer.append(zeros)
    hi_p, lo_p = np.array(hi_p), np.array(lo_p)
    # The zero pair: complex (upper one) or two real zeros; track the upper/slower one.
    z_up = np.array([max(z, key=lambda c: (c.imag, c.real)) if z else complex(math.nan, math.nan)
                     for z in zer])
    z_all = [(i, z) for i, zs in enumerate(zer) for z in zs if z.imag >= -1e-12]

    # Check the model equations used for the case markers against the tool's sweep.
    ch_s, mgl_s = 0.30, 10.5  # the sweep holds knee_f's C_H and m g l (tools/design/README.md)
    worst = 0.0
    for s in sweep:
        p, z = open_loop_pz(np, im, cm, k, num(s["ih"]), ch_s, mgl_s)
        order = lambda c: (round(c.real, 6), c.imag)  # noqa: E731
        tp = sorted((complex(a, b) for a, b in s["poles"]), key=order)
        mp = sorted(p, key=order)
        if len(tp) == len(mp):
            worst = max(worst, max(abs(x - y) / max(abs(x), 1e-9) for x, y in zip(tp, mp)))
    model_ok = worst < 1e-6
    if not model_ok:
        warn("Fig. 5: the case markers' model (3),(6) with the nominal I_M, C_M, k differs from "
             "the tool's sweep by %.2g relative (is the true plant perturbed?)" % worst)

    cases = []
    for tag, name, cih, cch, cmgl in HUMAN_CASES:
        p, z = open_loop_pz(np, im, cm, k, cih, cch, cmgl)
        hp, lp = split_pairs(np, p)
        zu = [c for c in z if c.imag >= -1e-12]
        cases.append((tag, name, cih, hp, lp, zu))

    from matplotlib.colors import LogNorm
    import matplotlib.cm as mcm
    norm = LogNorm(vmin=ih.min(), vmax=ih.max())
    cmap = plt.get_cmap("viridis")
    col = [cmap(norm(v)) for v in ih]

    fig = plt.figure(figsize=(14, 11.2))
    gs = fig.add_gridspec(2, 3, width_ratios=[1, 1, 0.045], height_ratios=[1, 1],
                          hspace=0.3, wspace=0.22)
    ax_o = fig.add_subplot(gs[0, 0])
    ax_l = fig.add_subplot(gs[0, 1])
    ax_h = fig.add_subplot(gs[1, 0])
    ax_g = fig.add_subplot(gs[1, 1])
    cax = fig.add_subplot(gs[:, 2])

    def draw_traj(ax, big):
        ms = 7 if big else 5
        ax.plot(hi_p.real, hi_p.imag, "-", color="0.6", lw=0.9, zorder=1)
        ax.plot(lo_p.real, lo_p.imag, "-", color="0.6", lw=0.9, zorder=1)
        zu_ok = np.isfinite(z_up.real)
        ax.plot(z_up.real[zu_ok], z_up.imag[zu_ok], "--", color="0.6", lw=0.9, zorder=1)
        ax.scatter(hi_p.real, hi_p.imag, marker="x", c=col, s=ms * 6, lw=1.4, zorder=3)
        ax.scatter(lo_p.real, lo_p.imag, marker="x", c=col, s=ms * 6, lw=1.4, zorder=3)
        ax.scatter([z.real for _, z in z_all], [z.imag for _, z in z_all], marker="o",
                   facecolors="none", edgecolors=[col[i] for i, _ in z_all], s=ms * 6, lw=1.3,
                   zorder=3)
        ax.axvline(0, color="k", lw=0.8)
        ax.axhline(0, color="k", lw=0.8)

    def draw_cases(ax, which, offsets):
        for tag, name, cih, hp, lp, zu in cases:
            c = "crimson"
            pts = []
            if "hi" in which:
                pts.append(("p", hp))
            if "lo" in which and math.isfinite(lp.real):
                pts.append(("p", lp))
            if "z" in which:
                pts += [("z", z) for z in zu]
            for kind, v in pts:
                if kind == "p":
                    ax.plot(v.real, v.imag, marker="X", ms=11, color=c, mec="k", mew=0.7,
                            zorder=6)
                else:
                    ax.plot(v.real, v.imag, marker="o", ms=10, mfc="none", mec=c, mew=2.0,
                            zorder=6)
                off = offsets.get((tag, kind), offsets.get(tag, (8, 6)))
                if off is None:
                    continue
                ax.annotate("(%s)" % tag, xy=(v.real, v.imag), xytext=off,
                            textcoords="offset points", fontsize=10, color=c, fontweight="bold",
                            zorder=7, arrowprops=dict(arrowstyle="-", color=c, lw=0.7),
                            bbox=dict(boxstyle="round,pad=0.12", fc="white", ec="none",
                                      alpha=0.8))

    # (a) overview of the upper half plane
    draw_traj(ax_o, False)
    draw_cases(ax_o, ("hi", "lo", "z"), {("a", "p"): None, ("a", "z"): None, "b": None,
                                          "c": None, "d": None})
    ax_o.annotate("(a) ankle", xy=(cases[0][3].real, cases[0][3].imag), xytext=(-78, 8),
                  textcoords="offset points", fontsize=10, color="crimson", fontweight="bold",
                  bbox=dict(boxstyle="round,pad=0.12", fc="white", ec="none", alpha=0.85))
    ax_o.annotate("(a) ankle: real zeros", xy=(cases[0][5][0].real if cases[0][5] else 0, 0),
                  xytext=(-120, 75), textcoords="data", fontsize=9, color="crimson",
                  fontweight="bold", arrowprops=dict(arrowstyle="-", color="crimson", lw=0.7))
    ax_o.set_xlim(-275, 15)
    ax_o.set_ylim(-12, 470)
    ax_o.set_title("(a) overview, upper half plane (conjugates not drawn)")
    zoom_l = (-1.75, 0.15, 0, 11.0)
    zoom_h = (-1.25, 0.1, 36.5, 62)
    ax_o.add_patch(plt.Rectangle((-6, -4), 10, 70, fill=False, ec="k", lw=0.9, zorder=5))
    ax_o.annotate("zooms (b), (c): the other cases\n(b) knee_f, (c) knee_m, (d) grounded",
                  xy=(-6, 60), xytext=(-255, 150), textcoords="data", fontsize=8.5,
                  arrowprops=dict(arrowstyle="->", lw=0.8),
                  bbox=dict(boxstyle="round", fc="white", ec="0.6", alpha=0.9))

    # (b) the lightly damped pole pair and the zero pair
    draw_traj(ax_l, True)
    draw_cases(ax_l, ("lo", "z"), {("a", "p"): (-30, 8), ("a", "z"): (10, 6),
                                    ("b", "p"): (-34, -4), ("b", "z"): (12, 6),
                                    ("c", "p"): (-34, -14), ("c", "z"): (12, -10)})
    ax_l.set_xlim(zoom_l[0], zoom_l[1])
    ax_l.set_ylim(zoom_l[2], zoom_l[3])
    ax_l.set_title("(b) zoom: the lightly damped pole pair and the zero pair")
    ax_l.annotate("$I_H$ grows: pole and zero\nconverge on the imaginary axis\nand cancel "
                  "(toward 0)", xy=(-0.05, 0.8), xytext=(-1.1, 1.2), fontsize=8.5,
                  arrowprops=dict(arrowstyle="->", lw=0.8),
                  bbox=dict(boxstyle="round", fc="white", ec="0.6", alpha=0.9))

    # (c) the motor-spring pair converging to (8)
    draw_traj(ax_h, True)
    draw_cases(ax_h, ("hi",), {"a": (12, -4), "b": (-34, 10), "c": (-34, -12), "d": (14, -12)})
    ax_h.set_xlim(zoom_h[0], zoom_h[1])
    ax_h.set_ylim(zoom_h[2], zoom_h[3])
    ax_h.set_title("(c) zoom: the motor-spring pole pair, converging to (d) = poles of $P_n$ (8)")
    for ax in (ax_o, ax_l, ax_h):
        ax.set_xlabel("real part [rad/s]")
        ax.set_ylabel("imaginary part [rad/s]")

    # (d) damping and cancellation of the lightly damped pair against I_H
    zeta_p = -lo_p.real / np.abs(lo_p)
    zeta_hi = -hi_p.real / np.abs(hi_p)
    gap = np.abs(lo_p - z_up) / np.abs(lo_p)
    ax_g.loglog(ih, zeta_p, "-x", color="tab:red", ms=5, label=r"damping ratio $\zeta$ of the "
                r"lightly damped pole pair")
    ax_g.loglog(ih, zeta_hi, "-x", color="tab:blue", ms=5,
                label=r"$\zeta$ of the motor-spring pole pair")
    ax_g.loglog(ih, gap, "-o", color="k", ms=4, mfc="none",
                label=r"pole-zero gap $|p - z| / |p|$ (lightly damped pair)")
    for tag, name, cih, hp, lp, zu in cases:
        if math.isfinite(cih):
            ax_g.axvline(cih, color="crimson", ls=":", lw=1.0)
            ax_g.annotate("(%s)" % tag, xy=(cih, 1.0), xycoords=("data", "axes fraction"),
                          xytext=(2, -14 if tag != "c" else -28), textcoords="offset points",
                          color="crimson", fontweight="bold", fontsize=10)
    ax_g.set_xlabel(r"$I_H$ [kg m$^2$] (log)")
    ax_g.set_ylabel("[-] (log)")
    ax_g.set_title("(d) damping ratios and pole-zero gap against $I_H$ (sweep points)")
    ax_g.legend(loc="lower left", fontsize=8.5, framealpha=0.93)
    ax_g.grid(True, which="minor", alpha=0.12)

    sm = mcm.ScalarMappable(norm=norm, cmap=cmap)
    sm.set_array([])
    cax.grid(False)
    cb = fig.colorbar(sm, cax=cax)
    cb.set_label(r"$I_H$ of the sweep point [kg m$^2$] ($C_H$ = %g, $m g l$ = %g held)"
                 % (ch_s, mgl_s))

    from matplotlib.lines import Line2D
    handles = [Line2D([], [], ls="none", marker="x", color="0.3", mew=1.4, ms=7,
                      label="pole (sweep; colour = $I_H$)"),
               Line2D([], [], ls="none", marker="o", mfc="none", mec="0.3", mew=1.3, ms=7,
                      label="zero (sweep)"),
               Line2D([], [], ls="none", marker="X", color="crimson", mec="k", ms=10,
                      label="case pole"),
               Line2D([], [], ls="none", marker="o", mfc="none", mec="crimson", mew=2, ms=9,
                      label="case zero")]
    case_txt = "\n".join(
        "(%s) %s%s" % (tag, CASE_LABEL[name],
                       (": $I_H$ = %g, $C_H$ = %g, $m g l$ = %g" % (cih, cch, cmgl))
                       if math.isfinite(cih) else r" ($I_H \to \infty$): $P_n$ (8), no zeros")
        for tag, name, cih, cch, cmgl in HUMAN_CASES)
    ax_o.legend(handles=handles, loc="upper left", fontsize=8.5, framealpha=0.93)
    ax_h.text(0.97, 0.97, "cases (docs/protocols.md), in kg m$^2$, N m s/rad, N m:\n" + case_txt,
              transform=ax_h.transAxes, ha="right", va="top", fontsize=8.3,
              bbox=dict(boxstyle="round", fc="white", ec="0.6", alpha=0.93))

    fig.suptitle("Fig. 5: poles and zeros of the continuous open loop $\\tau_M \\to E$ "
                 "(plant only, no controller) as $I_H$ grows\n"
                 "sweep: fja_design, $I_H$ = %g ... %g kg m$^2$ (%d points); "
                 "$I_M$ = %g, $C_M$ = %g, $k$ = %g; cases (a)-(d) computed here from (3), (6)-(8)%s"
                 % (ih.min(), ih.max(), len(ih), round(im, 6), round(cm, 6), round(k, 6),
                    " (agrees with the sweep to %.0e)" % max(worst, 1e-16) if model_ok
                    else " (DIFFERS from the sweep)"),
                 fontsize=11.5)
    fig.subplots_adjust(left=0.06, right=0.94, top=0.9, bottom=0.06)
    footer(fig, source)
    return save(fig, plt, out_dir, "fig5_poles_zeros.png")


# ----------------------------------------------------------------------------- Fig. 9 overlay

def fig_p3_prediction(plt, np, rep, sim_cases, measured, out_dir, source):
    """sim_cases: {case: the simulator's P3 case dict}; measured: {case: (f, g, ph, clip)}."""
    pred = {c["case"]: c for c in rep.get("cases", [])}
    if not pred:
        raise PlotError("the design report has no cases")
    names = [n for n in P3_CASES if n in pred and n in measured] + \
        [n for n in pred if n in measured and n not in P3_CASES]
    if not names:
        raise PlotError("no case is both in the design report and in the simulator's P3")

    fig, axes = plt.subplots(4, len(names), figsize=(4.3 * len(names) + 1.0, 12.6),
                             sharex=True, squeeze=False,
                             gridspec_kw=dict(height_ratios=[1.25, 0.8, 1.25, 0.8]))
    f_all = []
    for j, name in enumerate(names):
        p = pred[name]
        pf = np.array([num(q["f"]) for q in p["points"]])
        pg = np.array([num(q["gain_db"]) for q in p["points"]])
        pp = np.array([num(q["phase_deg"]) for q in p["points"]])
        f, g, ph, clip = (np.array(v, dtype=float) for v in measured[name])
        clip = clip.astype(bool)
        f_all += list(pf) + list(f)
        # prediction at the simulator's frequencies (the grids are the same by construction;
        # interpolation in log f covers a different grid)
        lg = np.interp(np.log(f), np.log(pf), pg)
        lp = np.interp(np.log(f), np.log(pf), pp)
        dg, dp = g - lg, ph - lp
        col = CASE_COLOR.get(name, "k")
        mk = CASE_MARKER.get(name, "o")
        axm, axdg, axp, axdp = axes[:, j]
        for ax in axes[:, j]:
            ax.axvspan(0.0, HUMAN_BAND_HZ, color="gold", alpha=0.13, lw=0)
        axm.axhspan(-0.5, 0.5, color="tab:green", alpha=0.1, lw=0)
        axm.axhline(-3, color="0.35", ls="--", lw=0.9)
        for ax in (axm, axp, axdg, axdp):
            ax.axhline(0, color="0.3", lw=0.8)
        axm.plot(pf, pg, "-", color="k", lw=1.6, zorder=2)
        axp.plot(pf, pp, "-", color="k", lw=1.6, zorder=2)
        fc = np.where(clip, "white", col)
        for ax, y in ((axm, g), (axp, ph)):
            ax.scatter(f, y, marker=mk, s=26, facecolors=fc, edgecolors=col, lw=1.1, zorder=3)
        sp = num(p.get("sat_pred_hz"))
        # deviation scales from the points below the predicted current limit (at least
        # +-0.3 dB / +-3 deg); the points beyond it are drawn as arrows on the edge
        lin = f <= 0.9 * sp if math.isfinite(sp) else np.ones(f.shape, bool)
        for ax, y, floor, unit in ((axdg, dg, 0.3, "dB"), (axdp, dp, 3.0, "deg")):
            m = float(np.nanmax(np.abs(y[lin]))) if lin.any() else floor
            lim = max(floor, 1.6 * m)
            ax.set_ylim(-lim, lim)
            inr = np.abs(y) <= lim
            ax.plot(f[inr], y[inr], "-", color=col, lw=0.8, alpha=0.7)
            ax.scatter(f[inr], y[inr], marker=mk, s=26, facecolors=fc[inr], edgecolors=col,
                       lw=1.1, zorder=3)
            off = ~inr
            if off.any():
                ax.scatter(f[off], np.sign(y[off]) * 0.9 * lim, marker="v", s=34, color=col,
                           zorder=3)
                ax.text(0.97, 0.13 if unit == "dB" else 0.95,
                        "%d off scale, to %s %s\n(beyond the current limit)"
                        % (off.sum(), fmt(float(y[off][np.argmax(np.abs(y[off]))]), 2), unit),
                        transform=ax.transAxes, ha="right",
                        va="bottom" if unit == "dB" else "top", fontsize=7.6, color=col,
                        bbox=dict(boxstyle="round", fc="white", ec="none", alpha=0.85))
        sl = num(sim_cases.get(name, {}).get("sat_limit_hz"))
        for ax in axes[:, j]:
            if math.isfinite(sp):
                ax.axvline(sp, color="k", ls="-.", lw=0.9, alpha=0.7)
            if math.isfinite(sl):
                ax.axvline(sl, color=col, ls=":", lw=1.3)
        # deviation figures on the points where the current limit was not reached, <= 8 Hz
        band = (f <= HUMAN_BAND_HZ + 1e-9)
        nclip = int(np.sum(clip[band]))
        dga = float(np.max(np.abs(dg[band]))) if band.any() else math.nan
        dpa = float(np.max(np.abs(dp[band]))) if band.any() else math.nan
        note = "" if not nclip else "\n(%d of %d points there hollow)" % (nclip, int(band.sum()))
        axdg.text(0.03, 0.95, "<= 8 Hz: max |sim - pred| %s dB%s" % (fmt(dga, 2), note),
                  transform=axdg.transAxes, va="top", ha="left", fontsize=7.8,
                  bbox=dict(boxstyle="round", fc="white", ec="0.6", alpha=0.9))
        axdp.text(0.03, 0.05, "<= 8 Hz: max |sim - pred| %s deg%s" % (fmt(dpa, 2), note),
                  transform=axdp.transAxes, va="bottom", ha="left", fontsize=7.8,
                  bbox=dict(boxstyle="round", fc="white", ec="0.6", alpha=0.9))
        axm.set_title("%s\n-3 dB bw: linear pred. %s Hz, sim. %s Hz" % (
            CASE_LABEL.get(name, name),
            ("> Nyquist" if p.get("bw_beyond_nyquist") else fmt(num(p.get("bw_3db_hz")), 3)),
            ("> %s" % fmt(num(sim_cases.get(name, {}).get("bw_3db_hz")), 3)
             if sim_cases.get(name, {}).get("bw_3db_beyond_grid")
             else fmt(num(sim_cases.get(name, {}).get("bw_3db_hz")), 3))), fontsize=10.5)
        axdp.set_xlabel("f [Hz] (log)")

    for row in (0, 2):
        lo = min(a.get_ylim()[0] for a in axes[row])
        hi = max(a.get_ylim()[1] for a in axes[row])
        if row == 0:
            lo, hi = min(lo, -3.6) - 0.3, max(hi, 1.0) + 0.4
        for a in axes[row]:
            a.set_ylim(lo, hi)
    axes[0, 0].set_ylabel(r"$|\tau_A/\tau_{des}|$ [dB]")
    axes[1, 0].set_ylabel("gain: sim - pred\n[dB]")
    axes[2, 0].set_ylabel(r"phase of $\tau_A/\tau_{des}$ [deg]")
    axes[3, 0].set_ylabel("phase: sim - pred\n[deg]")
    f_all = [v for v in f_all if math.isfinite(v) and v > 0]
    ticks = [t for t in (0.5, 1, 2, 5, 10, 20, 50) if min(f_all) / 1.12 <= t <= max(f_all) * 1.12]
    for a in axes.flat:
        a.set_xscale("log")
        a.set_xlim(min(f_all) / 1.12, max(f_all) * 1.12)
        a.grid(True, which="major", alpha=0.4)
        a.grid(True, which="minor", alpha=0.12)
    for a in axes[-1]:
        a.set_xticks(ticks)
        a.xaxis.set_major_formatter(plt.matplotlib.ticker.FuncFormatter(lambda v, _: "%g" % v))
        a.xaxis.set_minor_formatter(plt.matplotlib.ticker.NullFormatter())

    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch
    handles = [Line2D([], [], color="k", lw=1.6,
                      label="prediction: fja_design, linear discrete loop (no friction, "
                            "quantisation, current limit)"),
               Line2D([], [], ls="none", marker="o", color="0.35", ms=6,
                      label="simulation: fja_sim P3 (nonlinear plant, real firmware)"),
               Line2D([], [], ls="none", marker="o", mfc="white", mec="0.35", ms=6,
                      label="hollow: current limit reached in the window"),
               Line2D([], [], color="0.35", ls=":", lw=1.3,
                      label="simulation: current limit from (sat_limit_hz)"),
               Line2D([], [], color="k", ls="-.", lw=0.9,
                      label="prediction: command reaches the limit (sat_pred_hz)"),
               Patch(color="gold", alpha=0.3, label="human-motion band (<= 8 Hz)"),
               Patch(color="tab:green", alpha=0.2, label="+-0.5 dB"),
               Line2D([], [], color="0.35", ls="--", lw=0.9, label="-3 dB")]
    fig.legend(handles=handles, loc="lower center", ncol=3, fontsize=8.6, framealpha=0.95,
               bbox_to_anchor=(0.5, 0.012))
    fig.suptitle("Fig. 9, prediction against simulation: $Z_\\tau = \\tau_A/\\tau_{des}$ per case, "
                 "$\\tau_{des}$ = 1 N m sin(2$\\pi$ f t)\nrows 2 and 4: where the nonlinear plant "
                 "(friction, load torque, encoder quantisation, current limit) departs from the "
                 "linear model", fontsize=11.5)
    fig.tight_layout(rect=(0, 0.085, 1, 0.965))
    footer(fig, source)
    return save(fig, plt, out_dir, "p3_bode_prediction.png")


# ----------------------------------------------------------------------------- main

def main(argv):
    ap = argparse.ArgumentParser(
        prog="plot_design.py",
        description="Fig. 5 (and, with --json/--csv, the Fig. 9 prediction overlay) from the "
                    "design tool's report. plot_results.py calls this by default.")
    ap.add_argument("--design", default=DEFAULT_DESIGN,
                    help="design tool binary (default: %(default)s)")
    ap.add_argument("--design-json", metavar="FILE",
                    help="read a saved 'fja_design --json' report instead of running the tool")
    ap.add_argument("--sweep", type=int, default=DEFAULT_SWEEP,
                    help="I_H sweep points asked of the tool (default: %(default)s)")
    ap.add_argument("--json", metavar="FILE", help="saved 'fja_sim --json' output (for the "
                    "Fig. 9 overlay; with --csv)")
    ap.add_argument("--csv", metavar="DIR", help="directory of 'fja_sim --csv DIR'")
    ap.add_argument("--out", default=os.path.join(REPO, "docs", "figures"),
                    help="output directory (default: %(default)s)")
    args, design_args = ap.parse_known_args(argv)
    if args.sweep < 2:
        err("--sweep must be at least 2")
        return 2
    if (args.json is None) != (args.csv is None):
        err("--json and --csv go together")
        return 2
    import plot_results  # the simulator's side: its JSON reader and P3 points
    plt, np = plot_results.import_matplotlib()
    os.makedirs(args.out, exist_ok=True)
    status = 0
    try:
        if args.design_json:
            rep = read_design_json(args.design_json)
            src = "design: %s" % args.design_json
        else:
            rep = run_design(args.design, design_args, args.sweep)
            src = "design: %s --json --sweep %d%s" % (os.path.relpath(args.design, REPO),
                                                     args.sweep,
                                                     " " + " ".join(design_args) if design_args
                                                     else "")
    except PlotError as e:
        err(str(e))
        return 1
    try:
        print(fig_fig5(plt, np, rep, args.out, src))
    except (PlotError, KeyError, ValueError, TypeError, IndexError) as e:
        err("Fig. 5: %s" % e)
        status = 1
    if args.json:
        try:
            res = plot_results.parse_json_lines(open(args.json).read(), args.json)
            cases = {c["case"]: c for c in res["P3"]["cases"]}
            meas = {n: plot_results.p3_points(c, args.csv) for n, c in cases.items()}
            print(fig_p3_prediction(plt, np, rep, cases, meas, args.out,
                                    src + "; data: %s, %s" % (args.json, args.csv)))
        except (PlotError, plot_results.PlotError, KeyError, ValueError, TypeError,
                IndexError, OSError) as e:
            err("Fig. 9 overlay: %s" % e)
            status = 1
    return status


if __name__ == "__main__":
    sys.path.insert(0, HERE)
    sys.exit(main(sys.argv[1:]))
