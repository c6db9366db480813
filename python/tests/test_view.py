# SPDX-License-Identifier: Apache-2.0
"""fja.view: a png from a replayed capture (headless, Agg), and its frame rate printed."""
import os
import re
import subprocess
import sys
import time

import pytest

import fja
from conftest import PYTHON_DIR
from fja.fake import FakeJoint


@pytest.fixture(scope="module")
def capture(tmp_path_factory):
    """0.6 s of three fake joints streaming STATE every tick, joint 2 faulting half way."""
    pytest.importorskip("matplotlib")
    channel = f"fja-view-{os.getpid()}-{time.monotonic_ns()}"
    path = tmp_path_factory.mktemp("view") / "cap.csv"
    fakes = [FakeJoint(channel, node=n, state_div=1) for n in (1, 2, 3)]
    try:
        with fja.Bus(channel, interface="virtual") as bus:
            joints = [bus.joint(n) for n in (1, 2, 3)]
            for j in joints:
                j.wait_state(timeout_s=1.0)
            with fja.Recorder(*joints) as rec:
                time.sleep(0.3)
                fakes[1].trip(fja.FaultCause.JOINT_JUMP, 31.0)
                time.sleep(0.3)
            rec.to_csv(path)
    finally:
        for f in fakes:
            f.close()
    return path


def view(*args):
    env = dict(os.environ, PYTHONPATH=PYTHON_DIR, MPLBACKEND="Agg")
    return subprocess.run([sys.executable, "-m", "fja.view", *args], capture_output=True,
                          text=True, timeout=120, env=env)


def test_view_writes_a_png_of_a_replay_with_every_joint_drawn(capture, tmp_path):
    img = pytest.importorskip("matplotlib.image")
    np = pytest.importorskip("numpy")
    out = tmp_path / "view.png"
    r = view("--replay", str(capture), "--png", str(out))
    assert r.returncode == 0, r.stderr
    assert re.search(r"states of 3 joints", r.stdout)
    px = img.imread(str(out))
    h, w = px.shape[:2]
    assert w > 600 and h > 400

    def has(rgb, rows):
        band = px[rows[0]:rows[1], :, :3]
        return bool(np.any(np.all(np.abs(band - np.asarray(rgb) / 255.0) < 0.03, axis=-1)))
    # each joint's row holds its angle line (tab:green) and its velocity line (tab:orange)
    for k in range(3):
        rows = (k * h // 3, (k + 1) * h // 3)
        assert has((44, 160, 44), rows), f"row {k}: no angle line"
        assert has((255, 127, 14), rows), f"row {k}: no velocity line"
    # joint 2's fault: a marker (tab:red) in its row, none in the others'
    assert has((214, 39, 40), (h // 3, 2 * h // 3))
    assert not has((214, 39, 40), (0, h // 3)) and not has((214, 39, 40), (2 * h // 3, h))


def test_view_bench_prints_its_frame_rate(capture):
    r = view("--replay", str(capture), "--bench", "5")
    assert r.returncode == 0, r.stderr
    m = re.search(r"([\d.]+) frames per second \(([\d.]+) per CPU second; 3 joints", r.stdout)
    assert m, r.stdout
    assert float(m.group(1)) > 0.0 and float(m.group(2)) >= float(m.group(1))


def test_view_bench_live_receives_while_it_draws(capsys):
    """--bench live: three fake joints streaming STATE every tick; frames drawn back to
    back, the rate and the states received printed."""
    pytest.importorskip("matplotlib")
    from fja import view as V
    channel = f"fja-view-live-{os.getpid()}-{time.monotonic_ns()}"
    fakes = [FakeJoint(channel, node=n, state_div=1) for n in (1, 2, 3)]
    try:
        rc = V.main(["--iface", channel, "--interface", "virtual", "1", "2", "3",
                     "--bench", "5"])
    finally:
        for f in fakes:
            f.close()
    out = capsys.readouterr().out
    assert rc == 0, out
    m = re.search(r"5 frames in [\d.]+ s: ([\d.]+) frames per second \(([\d.]+) per CPU "
                  r"second, receiving included; 3 joints, (\d+) states per second", out)
    assert m, out
    assert float(m.group(1)) > 0.0 and int(m.group(3)) > 0


def test_track_keeps_exactly_the_window_across_compactions():
    """The per-joint window of rows: after 20 s of 1 kHz samples taken in uneven chunks
    (the buffer compacted and grown on the way), it holds exactly the samples of the last
    window, in order, and the moments the fault bits turned on within it."""
    np = pytest.importorskip("numpy")
    from fja.view import _Track
    tr = _Track(np)
    t = np.arange(20000) * 1e-3
    faults = np.zeros(len(t), dtype=int)
    faults[3000:3500] = 4     # on at 3.0 s: scrolled out by the end
    faults[17000:] = 1        # on at 17.0 s: in the last 5 s
    i, chunk = 0, 1
    while i < len(t):
        for k in range(i, min(i + chunk, len(t))):
            tr.add(float(t[k]), 0.5 * t[k], t[k], float(k), None if k % 7 == 0 else -t[k],
                   2, int(faults[k]))
        i += chunk
        tr.take(float(t[min(i, len(t)) - 1]) - 5.0)
        chunk = chunk * 3 % 997 + 1
    keep = t >= t[-1] - 5.0
    assert np.array_equal(tr.column("t"), t[keep])
    assert np.array_equal(tr.column("angle_rad"), np.arange(len(t))[keep].astype(float))
    vel = tr.column("velocity_rad_s")
    idx = np.arange(len(t))[keep]
    assert np.all(np.isnan(vel[idx % 7 == 0])) and np.array_equal(vel[idx % 7 != 0],
                                                                   -t[keep][idx % 7 != 0])
    assert tr.fault_times == [17.0] and tr.faults == 1 and tr.mode == 2
    assert tr.taken == len(t)


def test_view_needs_a_source():
    r = view("--png", "x.png")
    assert r.returncode == 2 and "--iface" in r.stderr
