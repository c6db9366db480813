# SPDX-License-Identifier: Apache-2.0
"""The Python library (python/fja) against fja_node and fja_vdrive in the qemu guest.

usage: python_host.py IFACE stream NODES MAX_S STOP  every STATE frame of NODES (1,2,3)
                                                  until the file STOP exists
       python_host.py IFACE heartbeat NODE SECONDS a mode held by the background heartbeat
       python_host.py IFACE context NODE           an exception inside `with joint` disables
       python_host.py IFACE params NODE DIR        dump, change, load, dump: the same bits

Prints what it measured, one "key value" per line, and exits 1 with a
"FAIL: ..." line when a check fails (the scenario scripts grep both).
"""
import math
import os
import statistics
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..",
                                "python"))

import fja  # noqa: E402


def fail(msg):
    print(f"FAIL: {msg}")
    sys.exit(1)


def stream(bus, nodes, max_s, stop_file):
    """Count and time every STATE frame of each node, from before the node starts
    until the scenario has stopped it (stop_file exists) and the library has
    taken no frame for 1 s; at most max_s.

    Prints, per node, the frames decoded and the gaps of the 4-bit counter
    (the scenario compares the count with the node's own count of steps, one
    STATE each); then the decoded frames per second over the stream and the
    host receive latency of a frame: the library's decode time (on the wall
    clock, from time.monotonic() and one offset taken at the start) minus the
    kernel's receive timestamp (SO_TIMESTAMP: python-can's msg.timestamp).
    """
    offset = time.time() - time.monotonic()
    joints = [bus.joint(n) for n in nodes]
    lat = []
    times = []

    def on(st):
        lat.append(st.host_time_s + offset - st.rx_time_s)
        times.append(st.host_time_s)
    for j in joints:
        j.on_state(on, source="STATE")
    print("listening", flush=True)
    end = time.monotonic() + max_s
    seen, quiet_since = -1, time.monotonic()
    while time.monotonic() < end:
        time.sleep(0.25)
        if bus.frames_received != seen:
            seen, quiet_since = bus.frames_received, time.monotonic()
        elif os.path.exists(stop_file) and time.monotonic() - quiet_since > 1.0:
            break
    if not times:
        fail("no STATE frame")
    dt = times[-1] - times[0]
    total = 0
    worst_lost = 0
    for j in joints:
        total += j.states_received
        worst_lost = max(worst_lost, j.state_lost)
        print(f"node {j.node}: decoded {j.states_received} lost {j.state_lost}")
    lat.sort()
    med = statistics.median(lat)
    p99 = lat[min(len(lat) - 1, int(math.ceil(0.99 * len(lat))) - 1)]
    print(f"decoded {total} STATE frames in {dt:.2f} s, {total / dt:.0f} per second")
    print(f"lost {worst_lost}")
    print(f"latency median {med * 1e3:.3f} ms p99 {p99 * 1e3:.3f} ms max {lat[-1] * 1e3:.3f} ms")
    st = joints[0].state
    if st is None or st.angle_rad is None or not math.isfinite(st.angle_rad):
        fail("no angle in the last state")
    if worst_lost != 0:
        fail(f"{worst_lost} STATE frames lost (counter gaps)")


def heartbeat(bus, node, seconds):
    j = bus.joint(node)
    j.wait_state(timeout_s=2.0)
    try:
        j.set_mode("torque")
    except fja.NodeError as e:
        # what latched since the clear, for the log (a stale encoder under
        # a stalled drive has been one cause)
        for ev in j.faults:
            print(f"FAULT frame: {ev.cause_name} at tick {ev.tick}, value {ev.value:g}")
        fail(f"SET_MODE torque refused: {e}")
    j.torque(0.5)
    if not j.heartbeat_running:
        fail("no heartbeat while TORQUE is held")
    time.sleep(seconds)  # no command from here: the heartbeat alone holds the mode
    st = j.wait_state(timeout_s=2.0)
    print(f"after {seconds} s: mode {st.mode.name}, faults {int(st.faults)}, "
          f"heartbeats {j.heartbeats_sent}, FAULT frames {len(j.faults)}")
    if st.mode != fja.Mode.TORQUE or j.faults:
        fail("the mode was not held")
    if j.heartbeats_sent < seconds / j.heartbeat_period_s * 0.8:
        fail("too few heartbeats")
    j.disable(wait=True)


def context(bus, node):
    j = bus.joint(node)
    j.wait_state(timeout_s=2.0)
    try:
        with j:
            j.set_mode("torque")
            j.torque(0.3)
            time.sleep(0.2)
            raise RuntimeError("the controller above the joint failed")
    except RuntimeError:
        pass
    else:
        fail("the exception did not propagate")
    time.sleep(0.1)
    st = j.wait_state(timeout_s=2.0)
    print(f"after the exception: mode {st.mode.name}, heartbeat {j.heartbeat_running}")
    if st.mode != fja.Mode.DISABLED or j.heartbeat_running:
        fail("the joint was not disabled on the exception")


def params(bus, node, workdir):
    j = bus.joint(node)
    j.wait_state(timeout_s=2.0)
    path = os.path.join(workdir, f"node{node}.params")
    first = j.params.dump(path)
    bits0 = {name: j.params.get_bits(name) for name in first}
    # change two, then load the file: every bit back
    j.params.set("ctrl.current_max_a", 4.25)
    j.params.set("state_div", 7)
    if j.params.get("state_div") != 7:
        fail("PARAM_WRITE not staged")
    written = j.params.load(path)
    bits1 = {name: j.params.get_bits(name) for name in first}
    diff = [n for n in bits0 if bits0[n] != bits1[n]]
    print(f"dumped {len(first)} parameters to {path}, loaded {len(written)}; "
          f"differing after load: {len(diff)}")
    if diff:
        fail(f"not the same bits after load: {diff[:5]}")
    second = os.path.join(workdir, f"node{node}.again.params")
    j.params.dump(second)
    with open(path, encoding="ascii") as a, open(second, encoding="ascii") as b:
        la = [x for x in a if not x.startswith("#")]
        lb = [x for x in b if not x.startswith("#")]
    if la != lb:
        fail("a second dump is not the same file")
    print("a second dump is the same file, line for line")


def main(argv):
    if len(argv) < 3:
        print(__doc__)
        return 2
    iface, what = argv[1], argv[2]
    with fja.Bus(iface) as bus:
        if what == "stream":
            stream(bus, [int(n) for n in argv[3].split(",")], float(argv[4]), argv[5])
        elif what == "heartbeat":
            heartbeat(bus, int(argv[3]), float(argv[4]))
        elif what == "context":
            context(bus, int(argv[3]))
        elif what == "params":
            params(bus, int(argv[3]), argv[4])
        else:
            print(__doc__)
            return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
