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


GROUP = "239.74.163.2"  # python-can's IPv4 multicast group


@pytest.fixture
def udp_port():
    """A UDP port for python-can's udp_multicast (a real socket between processes);
    skip where the host cannot loop multicast back to itself."""
    import random
    import can
    port = random.randrange(20000, 60000)
    try:
        b = can.Bus(channel=GROUP, interface="udp_multicast", port=port)
    except Exception as e:  # noqa: BLE001 - no msgpack, no multicast route, ...
        pytest.skip(f"udp_multicast unavailable: {e}")
    try:
        b.send(can.Message(arbitration_id=0x7FF, is_extended_id=False, data=b""))
        if b.recv(1.0) is None:
            pytest.skip("udp_multicast: the host does not loop multicast back")
    except can.CanError as e:
        pytest.skip(f"udp_multicast: {e}")
    finally:
        b.shutdown()
    return port


def streamer(port, duration_s, *nodes):
    """python3 -m fja.fake in a process of its own: the joints stream STATE every tick."""
    env = dict(os.environ, PYTHONPATH=PYTHON_DIR)
    return subprocess.Popen([sys.executable, "-m", "fja.fake", "--iface", GROUP, "--port",
                             str(port), "--duration-s", str(duration_s),
                             *[str(n) for n in nodes]],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)


def sent_counts(out):
    """{node: (STATE, STATUS)} from the streamer's output."""
    return {int(n): (int(a), int(b))
            for n, a, b in re.findall(r"node (\d+): sent STATE (\d+) STATUS (\d+)", out)}


def test_live_pipeline_decodes_every_frame_of_three_joints_at_1khz(udp_port):
    """The receiving process and the drawing, live: three joints streaming STATE every
    tick from another process for 3 s over a real socket; the view draws meanwhile.
    Every frame each joint sent is decoded (STATE and STATUS, node by node), the
    counters show none lost, the socket dropped none, and every row reached the view."""
    pytest.importorskip("matplotlib")
    from fja.receiver import Receiver
    from fja.view import View
    with Receiver([1, 2, 3], GROUP, "udp_multicast", bus_kwargs={"port": udp_port}) as rx:
        view = View([1, 2, 3], 5.0, headless=True, source=rx)
        p = streamer(udp_port, 3.0, 1, 2, 3)
        while p.poll() is None:
            view.update(time.monotonic())
        out, err = p.communicate()
        assert p.returncode == 0, err
        sent = sent_counts(out)
        assert sorted(sent) == [1, 2, 3], out
        # the last frames in flight: wait until the counts stand still
        last, end = None, time.monotonic() + 5.0
        while time.monotonic() < end:
            time.sleep(0.2)
            now = rx.stats()["decoded"]
            if now == last:
                break
            last = now
        view.update(time.monotonic())
        st = rx.stats()
    assert view.frames > 0
    for n in (1, 2, 3):
        got = st["nodes"][n]
        assert (got["state"], got["status"]) == sent[n], (n, got, sent[n])
        assert got["state_lost"] == 0 and got["status_lost"] == 0, (n, got)
        assert view.tracks[n].taken == sum(sent[n]), n
    assert st["socket_drops"] == 0
    assert st["decoded"] == sum(sum(v) for v in sent.values())
    assert rx.overrun == 0


def test_view_bench_live_prints_the_rate_and_the_receivers_counts(udp_port):
    """--bench live: the view draws while a streamer sends; the rate, the states
    received and the receiver's counters printed."""
    pytest.importorskip("matplotlib")
    env = dict(os.environ, PYTHONPATH=PYTHON_DIR, MPLBACKEND="Agg")
    v = subprocess.Popen([sys.executable, "-m", "fja.view", "--iface", GROUP, "--interface",
                          "udp_multicast", "--port", str(udp_port), "1", "2", "3", "--bench",
                          "100000", "--duration-s", "2"],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    try:
        line = v.stderr.readline()
        assert line.startswith("listening on udp_multicast"), line
        p = streamer(udp_port, 4.0, 1, 2, 3)
        out, err = v.communicate(timeout=60)
        p.communicate(timeout=60)
    finally:
        v.kill()
    assert v.returncode == 0, out + err
    m = re.search(r"(\d+) frames in [\d.]+ s: ([\d.]+) frames per second \(([\d.]+) per CPU "
                  r"second of the drawing process; 3 joints, (\d+) states per second", out)
    assert m, out
    assert int(m.group(1)) > 0 and float(m.group(2)) > 0.0 and int(m.group(4)) > 0
    m = re.search(r"receiver: (\d+) frames decoded \((\d+) per second\), (\d+) STATE; lost "
                  r"(\d+) \(counter gaps\), socket drops (\d+)", out)
    assert m, out
    assert int(m.group(1)) > 0 and int(m.group(3)) > 0


def test_receiver_refuses_the_in_process_virtual_bus():
    from fja.receiver import Receiver
    with pytest.raises(ValueError, match="virtual"):
        Receiver([1], "x", "virtual")


def test_receiver_says_why_it_cannot_open_the_bus():
    from fja.errors import BusError
    from fja.receiver import Receiver
    with pytest.raises(BusError, match="cannot open socketcan interface 'nosuchcan9'"):
        Receiver([1], "nosuchcan9", "socketcan").start()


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
