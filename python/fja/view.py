# SPDX-License-Identifier: Apache-2.0
"""A live view of joints: ``python3 -m fja.view --iface can0 1 2 3``.

Per joint one row of three plots over the last ``--window-s`` seconds
(default 5), scrolling: desired and actual torque (N m), joint angle (rad),
joint velocity (rad/s); the row's title gives the node, its mode and its
latched fault bits, and a red vertical line marks each moment a fault
latched (a FAULT frame, or the fault bits of STATUS turning on).  Angle and
velocity come from the STATE frame: run the joints with ``state_div``
(``fja_node --state-div 1``), else those plots stay empty.

    python3 -m fja.view --iface can0 1 2 3          live, in a window
    python3 -m fja.view --replay run.csv            a capture (fja.Recorder.to_csv)
    python3 -m fja.view --replay run.csv --png v.png  a snapshot, headless (Agg)
    python3 -m fja.view --iface can0 1 --png v.png --duration-s 3
    python3 -m fja.view --replay run.csv --bench 200  frames per second of the drawing
    python3 -m fja.view --iface can0 1 2 3 --bench 100  the same, live, and the receiver's counts
    python3 -m fja.view --interface udp_multicast --iface 239.74.163.2 --port 43113 1 2 3
                                            live over python-can's UDP multicast bus

How it keeps up: live, a process of its own (fja.receiver.Receiver) reads the
bus and decodes every STATE, STATUS and FAULT frame into NumPy ring buffers
in shared memory, one row per state, with a sequence counter per ring; this
process only draws.  Each frame it copies the rows that came (a consistent
slice) into a per-joint window of rows (no Python lists rebuilt),
decimates each line to two points per pixel column of its axes (a bucket's
min and max, so spikes stay visible; at most ``MAX_POINTS``), and redraws
only the 12 lines and the fault markers, unantialiased, onto a saved
background (blitting): the x axis is "seconds before now", so the axes do
not move while the data scroll.  The y limits follow the data in whole
round steps and move (a full redraw) only when the data leave them; the
titles (mode, faults) are in the background and redraw it when they
change.  ``--bench N`` prints what a frame costs, from a replay or live, and
live the receiver's counts: frames decoded, frames lost (the joints'
counters), the socket's drops.  A replay (and a View fed through
add_state) needs no receiver.  matplotlib from Debian (python3-matplotlib).
"""
from __future__ import annotations

import argparse
import math
import sys
import threading
import time
from typing import Dict, List, Optional, Sequence, Tuple

__all__ = ["View", "main", "MAX_POINTS"]

#: Points per line at most (each bucket of a decimated window gives its min and max).
MAX_POINTS = 600

_MODE_NAMES = {0: "DISABLED", 1: "ZERO_TORQUE", 2: "TORQUE", 3: "IMPEDANCE"}
#: Per joint, the series a row shows: (plot column, key, label).
_SERIES = ((0, "tau_des_nm", "desired"), (0, "tau_a_nm", "actual"),
           (1, "angle_rad", "angle"), (2, "velocity_rad_s", "velocity"))
_YLABELS = ("torque, N m", "angle, rad", "velocity, rad/s")


class _Track:
    """One joint's samples: given to it (``add`` a sample from any thread, ``put`` a
    block of rows of the receiver's rings), taken by the drawing loop.

    The drawing loop turns what came into rows of one NumPy array per frame
    (``take``), so the window is never rebuilt from Python lists."""

    # columns of rows: host time, then the series of _SERIES in order
    _COLS = ("t",) + tuple(k for _, k, _ in _SERIES)

    def __init__(self, np) -> None:
        self.np = np
        self.lock = threading.Lock()
        self.pending: List[Tuple[float, float, float, float, float, int, int]] = []
        self.blocks: List[object] = []  # (n, 7) arrays, the receiver's ROW_COLUMNS
        self.rows = np.empty((4096, len(self._COLS)))
        self.lo = 0  # rows[lo:n] is the window
        self.n = 0
        self.taken = 0  # samples taken since the start
        self.mode = 0
        self.faults = 0
        self.fault_times: List[float] = []

    def add(self, t: float, tau_des: float, tau_a: float, angle: Optional[float],
            vel: Optional[float], mode: int, faults: int) -> None:
        with self.lock:
            self.pending.append((t, tau_des, tau_a, math.nan if angle is None else angle,
                                 math.nan if vel is None else vel, mode, faults))

    def put(self, rows) -> None:
        """A block of rows, columns as fja.receiver.ROW_COLUMNS (drawing thread)."""
        if len(rows):
            with self.lock:
                self.blocks.append(rows)

    def mark_fault(self, t: float) -> None:
        with self.lock:
            self.fault_times.append(t)

    def take(self, keep_from: float) -> None:
        np = self.np
        with self.lock:
            new, self.pending = self.pending, []
            blocks, self.blocks = self.blocks, []
        if new:
            blocks.append(np.array(new, dtype=float))
        a = blocks[0] if len(blocks) == 1 else (np.concatenate(blocks) if blocks else None)
        if a is not None:
            self.taken += len(a)
            faults = a[:, 6]
            before = np.concatenate(([float(self.faults)], faults[:-1]))
            on = np.flatnonzero((faults != 0) & (before == 0))
            with self.lock:
                self.fault_times.extend(float(x) for x in a[on, 0])
            self.mode, self.faults = int(a[-1, 5]), int(a[-1, 6])
            k = len(a)
            if self.n + k > len(self.rows):
                live = self.rows[self.lo:self.n]
                cap = len(self.rows)
                while len(live) + k > cap // 2:
                    cap *= 2
                rows = np.empty((cap, len(self._COLS))) if cap != len(self.rows) else self.rows
                rows[:len(live)] = live
                self.rows, self.n, self.lo = rows, len(live), 0
            self.rows[self.n:self.n + k] = a[:, :5]
            self.n += k
        # what scrolled out
        self.lo += int(np.searchsorted(self.rows[self.lo:self.n, 0], keep_from))
        with self.lock:
            self.fault_times = [f for f in self.fault_times if f >= keep_from]

    def column(self, key: str):
        """The window's samples of one column (a view, not a copy)."""
        return self.rows[self.lo:self.n, self._COLS.index(key)]


def _decimate(np, t, y, n_max: int):
    """t, y thinned to about n_max points: each bucket's min and max, in time order."""
    n = len(t)
    if n <= n_max:
        return t, y
    buckets = n_max // 2
    size = int(math.ceil(n / buckets))
    pad = buckets * size - n
    yy = np.concatenate([y, np.full(pad, np.nan)]) if pad > 0 else y[: buckets * size]
    tt = np.concatenate([t, np.full(pad, t[-1])]) if pad > 0 else t[: buckets * size]
    yb = yy.reshape(buckets, size)
    tb = tt.reshape(buckets, size)
    with np.errstate(all="ignore"):
        lo = np.nanmin(np.where(np.isnan(yb), np.inf, yb), axis=1)
        hi = np.nanmax(np.where(np.isnan(yb), -np.inf, yb), axis=1)
    lo[~np.isfinite(lo)] = np.nan
    hi[~np.isfinite(hi)] = np.nan
    tm = tb[:, 0]
    te = tb[:, -1]
    out_t = np.empty(2 * buckets)
    out_y = np.empty(2 * buckets)
    out_t[0::2], out_t[1::2] = tm, te
    out_y[0::2], out_y[1::2] = lo, hi
    return out_t, out_y


class View:
    """The figure: one row per node, torque / angle / velocity, scrolling over window_s."""

    def __init__(self, nodes: Sequence[int], window_s: float = 5.0, *, headless: bool = False,
                 source=None):
        """nodes: one row each; window_s: seconds shown; headless: Agg, no window;
        source: a started fja.receiver.Receiver whose rings each update() reads (else
        the samples come through add_state / add_fault)."""
        import matplotlib
        if headless:
            matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        import numpy as np
        self.np = np
        self.plt = plt
        self.nodes = list(nodes)
        self.window_s = window_s
        self.source = source
        self.tracks: Dict[int, _Track] = {n: _Track(np) for n in self.nodes}
        rows = len(self.nodes)
        self.fig, axes = plt.subplots(rows, 3, figsize=(13, 2.6 * rows + 0.6), squeeze=False,
                                      sharex=True)
        self.axes = axes
        self.lines: Dict[Tuple[int, str], object] = {}
        self.titles = {}
        self.markers: Dict[int, List[object]] = {n: [] for n in self.nodes}
        colors = {"tau_des_nm": "tab:gray", "tau_a_nm": "tab:blue", "angle_rad": "tab:green",
                  "velocity_rad_s": "tab:orange"}
        for r, node in enumerate(self.nodes):
            for c in range(3):
                ax = axes[r][c]
                ax.set_xlim(-window_s, 0.0)
                ax.set_ylim(-1.0, 1.0)
                ax.grid(True, alpha=0.3)
                ax.set_ylabel(_YLABELS[c], fontsize=8)
                ax.tick_params(labelsize=7)
                if r == rows - 1:
                    ax.set_xlabel("s before now", fontsize=8)
            for c, key, label in _SERIES:
                # no antialiasing while live: the blitted lines are most of a
                # frame's cost (save_png draws them antialiased)
                (ln,) = axes[r][c].plot([], [], lw=1.0, color=colors[key], label=label,
                                        animated=True, antialiased=False)
                self.lines[(node, key)] = ln
            axes[r][0].legend(loc="upper left", fontsize=7)
            # the titles are in the background: a change (mode, faults) redraws it
            self.titles[node] = axes[r][1].set_title(f"joint {node}", fontsize=9)
        self.fig.tight_layout()
        self._bg = None
        self._ylim: Dict[Tuple[int, int], Tuple[float, float]] = {}
        self._title_text: Dict[int, Tuple[str, str]] = {}
        self._points: Dict[Tuple[int, int], int] = {}  # points per line, per axes
        self.frames = 0
        self.full_draws = 0  #: frames that redrew the whole figure (a y range moved)
        self.fig.canvas.mpl_connect("draw_event", self._on_draw)

    # -- data in ---------------------------------------------------------------------------
    def add_state(self, st) -> None:
        """One fja.State (any thread)."""
        tr = self.tracks.get(st.node)
        if tr is not None:
            tr.add(st.host_time_s, st.tau_des_nm, st.tau_a_nm, st.angle_rad, st.velocity_rad_s,
                   int(st.mode), int(st.faults))

    def add_fault(self, ev) -> None:
        """One fja.FaultEvent (any thread)."""
        tr = self.tracks.get(ev.node)
        if tr is not None:
            tr.mark_fault(ev.host_time_s)

    # -- drawing ---------------------------------------------------------------------------
    def _on_draw(self, _event) -> None:
        self._bg = self.fig.canvas.copy_from_bbox(self.fig.bbox)

    def _limits_for(self, ys) -> Optional[Tuple[float, float]]:
        """The y limits for the data: their range, 10 % more each side, then out to whole
        steps of a round size (1, 2 or 5 times a power of ten, about a fifth of the span),
        so that data wandering inside a step do not move them (each move is a full redraw)."""
        np = self.np
        vals = [y[np.isfinite(y)] for y in ys if len(y)]
        vals = [v for v in vals if len(v)]
        if not vals:
            return None
        lo = min(float(v.min()) for v in vals)
        hi = max(float(v.max()) for v in vals)
        span = max(hi - lo, 0.05)
        lo, hi = lo - 0.1 * span, hi + 0.1 * span
        raw = (hi - lo) / 5.0
        mag = 10.0 ** math.floor(math.log10(raw))
        step = next(m * mag for m in (1.0, 2.0, 5.0, 10.0) if m * mag >= raw)
        return math.floor(lo / step) * step, math.ceil(hi / step) * step

    def _points_for(self, r: int, c: int) -> int:
        """Points per line of an axes: two per pixel column (a bucket's min and max), at
        most MAX_POINTS; set at each full redraw (the axes' size is known then)."""
        n = self._points.get((r, c))
        if n is None:
            width = self.axes[r][c].bbox.width
            n = max(16, min(MAX_POINTS, 2 * int(width)))
            self._points[(r, c)] = n
        return n

    def update(self, now: float) -> None:
        """Take what arrived, set the lines, draw (blitting unless the background changed:
        a y range, a title)."""
        np = self.np
        relimit = self._bg is None
        if self.source is not None:
            for node in self.nodes:
                self.tracks[node].put(self.source.take_rows(node))
            for t, node, _code in self.source.take_faults():
                if node in self.tracks:
                    self.tracks[node].mark_fault(t)
        for r, node in enumerate(self.nodes):
            tr = self.tracks[node]
            tr.take(now - self.window_s)
            t = tr.column("t") - now
            for c in range(3):
                ys = []
                n_max = self._points_for(r, c)
                for cc, key, _ in _SERIES:
                    if cc == c:
                        tt, yy = _decimate(np, t, tr.column(key), n_max)
                        self.lines[(node, key)].set_data(tt, yy)
                        ys.append(yy)
                # the decimated lines keep every bucket's min and max: the same limits
                lim = self._limits_for(ys)
                old = self._ylim.get((r, c))
                if lim is not None and (old is None or lim[0] < old[0] or lim[1] > old[1]
                                        or (lim[1] - lim[0]) < 0.3 * (old[1] - old[0])):
                    self._ylim[(r, c)] = lim
                    self.axes[r][c].set_ylim(*lim)
                    relimit = True
            # the markers are kept and moved (a new artist per frame costs more)
            ms = self.markers[node]
            need = 3 * len(tr.fault_times)
            while len(ms) < need:
                ms.append(self.axes[r][len(ms) % 3].axvline(0.0, color="tab:red", lw=2.0,
                                                            animated=True))
            for k, m in enumerate(ms):
                if k < need:
                    x = tr.fault_times[k // 3] - now
                    m.set_xdata([x, x])
                    m.set_visible(True)
                else:
                    m.set_visible(False)
            fault = f", faults 0x{tr.faults:02X}" if tr.faults else ""
            title = (f"joint {node}: {_MODE_NAMES.get(tr.mode, tr.mode)}{fault}",
                     "red" if tr.faults else "black")
            if self._title_text.get(node) != title:
                self._title_text[node] = title
                self.titles[node].set_text(title[0])
                self.titles[node].set_color(title[1])
                relimit = True
        canvas = self.fig.canvas
        if relimit or self._bg is None:
            canvas.draw()  # the background (without the animated artists); _on_draw saves it
            self.full_draws += 1
        canvas.restore_region(self._bg)
        for ln in self.lines.values():
            self.fig.draw_artist(ln)
        for node in self.nodes:
            for m in self.markers[node]:
                if m.get_visible():
                    self.fig.draw_artist(m)
        canvas.blit(self.fig.bbox)
        self.frames += 1

    def save_png(self, path: str) -> None:
        """Write the figure as it stands, every artist drawn (not only the background)."""
        for a in self.lines.values():
            a.set_animated(False)
            a.set_antialiased(True)
        for ms in self.markers.values():
            for m in ms:
                m.set_animated(False)
        self.fig.savefig(path, dpi=90)
        for a in self.lines.values():
            a.set_animated(True)
            a.set_antialiased(False)
        for ms in self.markers.values():
            for m in ms:
                m.set_animated(True)
        self._bg = None  # the next frame redraws the background


# -- sources ----------------------------------------------------------------------------------
def load_replay(path: str):
    """A capture CSV (fja.Recorder.to_csv) as a list of fja.State, oldest first."""
    import csv
    from .bus import State
    from .protocol import FaultBit, Mode, StatusBit

    def num(v: str) -> Optional[float]:
        return None if v == "" else float(v)
    out = []
    with open(path, newline="", encoding="ascii") as f:
        for row in csv.DictReader(f):
            out.append(State(node=int(row["node"]), mode=Mode(int(row["mode"])),
                             status=StatusBit(int(row["status"])),
                             faults=FaultBit(int(row["faults"])), counter=int(row["counter"]),
                             tau_a_nm=float(row["tau_a_nm"]), tau_des_nm=float(row["tau_des_nm"]),
                             host_time_s=float(row["host_time_s"]),
                             rx_time_s=float(row["rx_time_s"]),
                             angle_rad=num(row.get("angle_rad", "")),
                             velocity_rad_s=num(row.get("velocity_rad_s", "")),
                             current_a=num(row.get("current_a", "")),
                             source="STATE" if row.get("state_frame") == "1" else "STATUS"))
    if not out:
        raise ValueError(f"{path}: no rows")
    return out


def _replay_into(view: View, states, until: float) -> int:
    """Feed view the states up to capture time `until`; returns how many were fed."""
    n = 0
    for st in states:
        if st.host_time_s > until:
            break
        view.add_state(st)
        n += 1
    return n


def main(argv: Optional[Sequence[str]] = None) -> int:
    ap = argparse.ArgumentParser(prog="python3 -m fja.view", description=__doc__.split("\n")[0])
    ap.add_argument("nodes", nargs="*", type=int, help="node ids (default: those of the replay)")
    ap.add_argument("--iface", help="SocketCAN interface, or python-can channel (live)")
    ap.add_argument("--interface", default="socketcan",
                    help="python-can interface type (socketcan; udp_multicast: --iface is the "
                         "multicast group)")
    ap.add_argument("--port", type=int, default=None,
                    help="udp_multicast: the UDP port (python-can's default 43113)")
    ap.add_argument("--replay", help="a capture CSV (fja.Recorder.to_csv) to play")
    ap.add_argument("--png", help="write one snapshot (headless, Agg) and exit")
    ap.add_argument("--window-s", type=float, default=5.0)
    ap.add_argument("--duration-s", type=float, default=None,
                    help="live with --png: listen this long first (default 2 s); with "
                         "--bench: draw for at most this long")
    ap.add_argument("--bench", type=int, default=0,
                    help="draw this many frames headless (from --replay, or live as fast as they "
                         "draw), print frames per second")
    ap.add_argument("--fps", type=float, default=30.0, help="drawing rate asked for")
    a = ap.parse_args(argv)
    if (a.iface is None) == (a.replay is None):
        ap.error("give --iface IF or --replay FILE")
    headless = bool(a.png or a.bench)
    if a.replay:
        states = load_replay(a.replay)
        nodes = a.nodes or sorted({st.node for st in states})
        view = View(nodes, a.window_s, headless=headless)
        t0, t1 = states[0].host_time_s, states[-1].host_time_s
        if a.bench:
            # the capture's last window, replayed at its own pace over `bench` frames
            start = max(t0, t1 - a.window_s)
            k = _replay_into(view, states, start)
            rest = states[k:]
            step = (t1 - start) / a.bench
            w0 = time.perf_counter()
            c0 = time.process_time()
            i = 0
            for f in range(1, a.bench + 1):
                until = start + f * step
                while i < len(rest) and rest[i].host_time_s <= until:
                    view.add_state(rest[i])
                    i += 1
                view.update(until)
            dt = time.perf_counter() - w0
            cpu = time.process_time() - c0
            n_rate = sum(1 for st in states if st.host_time_s > t1 - 1.0)
            # The CPU time is what the view costs; the wall time also holds what other
            # programs on the machine took from it.
            print(f"{a.bench} frames in {dt:.3f} s: {a.bench / dt:.1f} frames per second "
                  f"({a.bench / cpu:.1f} per CPU second; {len(nodes)} joints, {n_rate} states "
                  f"in the last second of the capture; {view.full_draws} full redraws)")
            return 0
        if a.png:
            _replay_into(view, states, t1)
            view.update(t1)
            view.save_png(a.png)
            print(f"{a.png}: {len(states)} states of {len(nodes)} joints, "
                  f"{t1 - t0:.2f} s of capture")
            return 0
        view.plt.show(block=False)
        w0 = time.monotonic()
        i = 0
        while view.plt.fignum_exists(view.fig.number):
            until = t0 + (time.monotonic() - w0)
            while i < len(states) and states[i].host_time_s <= until:
                view.add_state(states[i])
                i += 1
            view.update(until)
            view.plt.pause(1.0 / a.fps)
            if until > t1 + 1.0:
                w0 = time.monotonic()  # play it again
                i = 0
        return 0

    from .errors import BusError
    from .receiver import Receiver
    nodes = a.nodes or [1]
    kw = {} if a.port is None else {"port": a.port}
    rx = Receiver(nodes, a.iface, a.interface, window_s=a.window_s, bus_kwargs=kw)
    try:
        rx.start()
    except (BusError, ValueError) as e:
        print(f"fja.view: {e}", file=sys.stderr)
        return 1
    try:
        # the receiver listens (and keeps what comes) while the figure is made
        view = View(nodes, a.window_s, headless=headless, source=rx)
        print(f"listening on {a.interface} {a.iface}", file=sys.stderr, flush=True)
        if a.bench:
            return _bench_live(view, rx, nodes, a.bench, a.duration_s)
        if a.png:
            time.sleep(2.0 if a.duration_s is None else a.duration_s)
            view.update(time.monotonic())
            view.save_png(a.png)
            got = {n: len(view.tracks[n].column("t")) for n in nodes}
            print(f"{a.png}: states in the window per joint {got}")
            print(_receiver_line(rx.stats(), None))
            return 0 if all(got.values()) else 1
        view.plt.show(block=False)
        end = None if a.duration_s is None else time.monotonic() + a.duration_s
        w0, f0 = time.monotonic(), 0
        while view.plt.fignum_exists(view.fig.number) and (end is None or time.monotonic() < end):
            view.update(time.monotonic())
            view.plt.pause(1.0 / a.fps)
            if time.monotonic() - w0 >= 5.0:
                print(f"{(view.frames - f0) / (time.monotonic() - w0):.1f} frames per second",
                      file=sys.stderr)
                w0, f0 = time.monotonic(), view.frames
        return 0
    finally:
        rx.stop()


def _receiver_line(st: dict, dt: Optional[float]) -> str:
    """The receiver's counters as one line (rates over dt seconds when given)."""
    per = st["nodes"]
    state = sum(p["state"] for p in per.values())
    lost = sum(p["state_lost"] + p["status_lost"] for p in per.values())
    rate = f" ({st['decoded'] / dt:.0f} per second)" if dt else ""
    drops = "unknown" if st["socket_drops"] < 0 else str(st["socket_drops"])
    per_frame = (f", {st['cpu_s'] / st['decoded'] * 1e6:.0f} us a frame"
                 if st["decoded"] else "")
    return (f"receiver: {st['decoded']} frames decoded{rate}, {state} STATE; lost {lost} "
            f"(counter gaps), socket drops {drops}; its CPU {st['cpu_s']:.2f} s{per_frame}")


def _bench_live(view: "View", rx, nodes: Sequence[int], frames_max: int,
                duration_s: Optional[float]) -> int:
    """Frames drawn back to back while the joints stream (--bench N, live): from the
    first state (waited for up to 30 s) plus 1 s, N frames or duration_s, whichever
    ends first; the rate, and the receiver's counters."""
    end = time.monotonic() + 30.0
    while rx.stats()["decoded"] == 0 and time.monotonic() < end:
        time.sleep(0.05)
    time.sleep(1.0)
    view.update(time.monotonic())  # the first, full draw
    s0 = rx.stats()
    w0, c0 = time.perf_counter(), time.process_time()
    frames = 0
    while frames < frames_max and (duration_s is None or frames == 0
                                   or time.perf_counter() - w0 < duration_s):
        view.update(time.monotonic())
        frames += 1
    dt, cpu = time.perf_counter() - w0, time.process_time() - c0
    s1 = rx.stats()
    rate = sum(s1["nodes"][n]["rows"] - s0["nodes"][n]["rows"] for n in nodes) / dt
    print(f"{frames} frames in {dt:.3f} s: {frames / dt:.1f} frames per second "
          f"({frames / max(cpu, 1e-9):.1f} per CPU second of the drawing process; "
          f"{len(nodes)} joints, {rate:.0f} states per second received; {view.full_draws} "
          f"full redraws)")
    s1 = dict(s1, decoded=s1["decoded"] - s0["decoded"], cpu_s=s1["cpu_s"] - s0["cpu_s"])
    s1["nodes"] = {n: {k: v - s0["nodes"][n][k] for k, v in p.items()}
                   for n, p in s1["nodes"].items()}
    print(_receiver_line(s1, dt))
    return 0 if rate > 0 else 1


if __name__ == "__main__":
    sys.exit(main())
