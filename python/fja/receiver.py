# SPDX-License-Identifier: Apache-2.0
"""The live view's receiving process: the bus read and decoded apart from the drawing.

``Receiver(nodes, "can0")`` starts a process (``python3 -m fja.receiver``) that
opens the bus with python-can, takes every frame, decodes STATE, STATUS and
FAULT with the package's codec (:func:`fja.protocol.decode`) and writes them
into NumPy ring buffers in one block of shared memory
(``multiprocessing.shared_memory``); the drawing process reads them there
and never decodes.  Per joint one ring of rows, one row per STATE or STATUS
frame::

    host time (time.monotonic() at decoding, s), desired torque (N m),
    spring torque (N m), joint angle (rad), joint velocity (rad/s), mode, fault bits

A STATE row carries the mode, fault bits and desired torque of the joint's
last STATUS (DISABLED, 0, NaN before the first), a STATUS row the angle and
velocity of its last STATE (NaN before the first), as :class:`fja.State`
does.  FAULT frames go to a ring of their own (host time, node, cause).

Consistent slices: each ring has a sequence counter, the number of rows
written since the start.  The receiver writes a row, then the counter; the
reader reads the counter, copies the rows below it, reads the counter again
and keeps only the rows the writer cannot have overwritten meanwhile
(those at or above the second count minus the ring's length).  The writer
never waits for the reader.  (The two stores are in program order on
x86-64, whose stores are not reordered; the rows are whole float64 stores.)

Frames lost, counted where they can be seen:

* each joint's STATE counter (4 bits) and STATUS counter (8 bits): a gap is
  frames the joint sent that did not arrive (a loss of a multiple of 16
  STATE frames in one run is invisible to the 4-bit counter);
* the socket's own drops (a full receive queue): on SocketCAN the kernel's
  count with each frame (``SO_RXQ_OVFL``; python-can opens the socket and
  sets its filters, this process reads it with ``recvmsg`` to get the count);
  on python-can's ``udp_multicast`` the socket's ``drops`` in
  ``/proc/net/udp``; on other interfaces unknown (-1).

The socket's receive buffer is raised to ``rcvbuf_bytes`` (4 MiB;
``SO_RCVBUFFORCE`` where permitted, else ``SO_RCVBUF`` up to the system's
``rmem_max``) so that the drawing or anything else holding the CPU for a
while does not overflow it.
"""
from __future__ import annotations

import json
import math
import mmap
import os
import select
import socket
import struct
import subprocess
import sys
import time
from multiprocessing import shared_memory
from typing import Dict, List, Optional, Sequence

__all__ = ["Receiver", "ROW_COLUMNS"]

#: The columns of a row of a joint's ring.
ROW_COLUMNS = ("t", "tau_des_nm", "tau_a_nm", "angle_rad", "velocity_rad_s", "mode", "faults")
_NCOL = len(ROW_COLUMNS)

# header words (int64)
_H_MAGIC, _H_STATE, _H_STOP, _H_RECEIVED, _H_DECODED, _H_DROPS, _H_CPU_NS, _H_FAULTS, \
    _H_ERRORS, _H_RCVBUF = range(10)
_H_JOINT = 16  # then per joint _J_WORDS words
_J_ROWS, _J_STATE, _J_STATUS, _J_STATE_LOST, _J_STATUS_LOST, _J_FAULT = range(6)
_J_WORDS = 8
_MAGIC = 0x464A4131  # "FJA1"
_FAULT_CAP = 1024
_ST_STARTING, _ST_LISTENING, _ST_ENDED = 0, 1, 2

_SO_RXQ_OVFL = getattr(socket, "SO_RXQ_OVFL", 40)  # Linux asm-generic/socket.h
_SO_RCVBUFFORCE = getattr(socket, "SO_RCVBUFFORCE", 33)
_SO_TIMESTAMPNS = getattr(socket, "SO_TIMESTAMPNS", 35)


class _Layout:
    """Views of the shared block: header words, the joints' rings, the FAULT ring."""

    def __init__(self, np, buf, n_joints: int, capacity: int) -> None:
        self.capacity = capacity
        h_words = _H_JOINT + _J_WORDS * n_joints
        self.header = np.ndarray((h_words,), dtype=np.int64, buffer=buf)
        off = 8 * h_words
        self.rows = np.ndarray((n_joints, capacity, _NCOL), dtype=np.float64, buffer=buf,
                               offset=off)
        off += self.rows.nbytes
        self.faults = np.ndarray((_FAULT_CAP, 3), dtype=np.float64, buffer=buf, offset=off)

    @staticmethod
    def size(n_joints: int, capacity: int) -> int:
        return (8 * (_H_JOINT + _J_WORDS * n_joints) + 8 * n_joints * capacity * _NCOL
                + 8 * _FAULT_CAP * 3)

    def joint(self, j: int, word: int) -> int:
        return _H_JOINT + _J_WORDS * j + word


def _capacity_for(window_s: float) -> int:
    """Rows per joint's ring: a power of two holding the window plus 2 s at 4096 rows/s
    (four times a joint at 1 kHz STATE with its STATUS)."""
    need = int(math.ceil((window_s + 2.0) * 4096))
    cap = 1 << 12
    while cap < need:
        cap <<= 1
    return cap


class Receiver:
    """The receiving process and its shared rings (see the module text).

    nodes: the joints (node ids 1..63) to keep; channel, interface and
    bus_kwargs: python-can's (``fja.Bus`` opens the same way, with the
    command protocol's filters); window_s: the drawing's window, which sets
    the rings' length.  start() returns once the bus is open (BusError when
    it cannot be), stop() ends the process.  Use as a context manager.
    """

    def __init__(self, nodes: Sequence[int], channel: str = "can0",
                 interface: str = "socketcan", *, window_s: float = 5.0,
                 bus_kwargs: Optional[dict] = None, rcvbuf_bytes: int = 4 << 20) -> None:
        import numpy as np
        self.np = np
        self.nodes = list(nodes)
        if not self.nodes or any(not 1 <= n <= 63 for n in self.nodes):
            raise ValueError(f"nodes {self.nodes}: give one or more of 1..63")
        if interface == "virtual":
            raise ValueError("python-can's virtual bus does not reach another process: "
                             "give socketcan or udp_multicast")
        self.channel = channel
        self.interface = interface
        self.bus_kwargs = dict(bus_kwargs or {})
        self.rcvbuf_bytes = rcvbuf_bytes
        self.capacity = _capacity_for(window_s)
        self._shm: Optional[shared_memory.SharedMemory] = None
        self._proc = None
        self._lay: Optional[_Layout] = None
        self._read = [0] * len(self.nodes)  # rows taken per joint by take_rows
        self._faults_read = 0
        self.overrun = 0  #: rows the reader skipped (overwritten before it read them)
        self.final: Optional[Dict[str, object]] = None  #: stats() as stop() left them

    # -- life cycle ------------------------------------------------------------------
    def start(self, timeout_s: float = 120.0) -> "Receiver":
        """Make the rings, start the process, wait until it listens (BusError if it
        cannot open the bus, or does not say so within timeout_s: long, because a slow
        or emulated machine takes tens of seconds to import NumPy and python-can)."""
        from .errors import BusError
        size = _Layout.size(len(self.nodes), self.capacity)
        self._shm = shared_memory.SharedMemory(create=True, size=size)
        self._lay = _Layout(self.np, self._shm.buf, len(self.nodes), self.capacity)
        self._lay.header[:] = 0
        self._lay.header[_H_MAGIC] = _MAGIC
        # A program of its own (python3 -m fja.receiver), not multiprocessing's spawn or
        # fork: spawn runs the caller's main module again, fork copies a process that
        # may hold a GUI's threads.
        pkg_root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
        env = dict(os.environ)
        env["PYTHONPATH"] = os.pathsep.join(p for p in (pkg_root, env.get("PYTHONPATH"))
                                            if p)
        cfg = {"shm": self._shm.name, "nodes": self.nodes, "capacity": self.capacity,
               "channel": self.channel, "interface": self.interface,
               "bus_kwargs": self.bus_kwargs, "rcvbuf_bytes": self.rcvbuf_bytes}
        self._proc = subprocess.Popen([sys.executable, "-m", "fja.receiver", json.dumps(cfg)],
                                      stdout=subprocess.PIPE, stdin=subprocess.DEVNULL,
                                      env=env, text=True)
        try:
            r, _, _ = select.select([self._proc.stdout], [], [], timeout_s)
            line = self._proc.stdout.readline().strip() if r else ""
        except BaseException:
            self.stop()
            raise
        self._proc.stdout.close()
        if line != "listening":
            self.stop()
            raise BusError(line[len("error: "):] if line.startswith("error: ") else
                           f"the receiver did not open {self.interface} interface "
                           f"{self.channel!r} within {timeout_s} s")
        return self

    def stop(self) -> Dict[str, object]:
        """End the process (it reads what its socket holds first) and free the rings;
        returns the final stats() (also in ``final``)."""
        if self._lay is not None:
            self._lay.header[_H_STOP] = 1
        if self._proc is not None:
            try:
                self._proc.wait(timeout=5.0)
            except subprocess.TimeoutExpired:
                self._proc.kill()
                self._proc.wait()
            self._proc = None
        if self._lay is not None:
            self.final = self.stats()
            self._lay = None
        if self._shm is not None:
            try:
                self._shm.close()
            except BufferError:
                pass  # a view of it still held somewhere: freed with the process
            self._shm.unlink()
            self._shm = None
        return self.final or {}

    def __enter__(self) -> "Receiver":
        return self.start()

    def __exit__(self, *exc) -> None:
        self.stop()

    # -- reading ---------------------------------------------------------------------
    def stats(self) -> Dict[str, object]:
        """Counters: frames received and decoded, socket drops (-1: unknown), the
        receiver's CPU time (s), receive errors, the receive buffer (bytes, as the
        kernel reports it), and per node the STATE / STATUS / FAULT frames decoded and
        the STATE / STATUS frames the counters show lost."""
        if self._lay is None:
            return dict(self.final or {})
        h = self._lay.header
        per = {}
        for j, n in enumerate(self.nodes):
            w = lambda k: int(h[self._lay.joint(j, k)])  # noqa: E731
            per[n] = {"rows": w(_J_ROWS), "state": w(_J_STATE), "status": w(_J_STATUS),
                      "state_lost": w(_J_STATE_LOST), "status_lost": w(_J_STATUS_LOST),
                      "fault": w(_J_FAULT)}
        return {"received": int(h[_H_RECEIVED]), "decoded": int(h[_H_DECODED]),
                "socket_drops": int(h[_H_DROPS]), "cpu_s": int(h[_H_CPU_NS]) * 1e-9,
                "errors": int(h[_H_ERRORS]), "rcvbuf_bytes": int(h[_H_RCVBUF]),
                "ended": int(h[_H_STATE]) == _ST_ENDED, "overrun": self.overrun, "nodes": per}

    def take_rows(self, node: int):
        """The rows of node written since the last call, oldest first, as an (n, 7) array
        (ROW_COLUMNS); rows the writer overwrote before they were read are skipped and
        counted in ``overrun``."""
        np = self.np
        lay = self._lay
        j = self.nodes.index(node)
        word = lay.joint(j, _J_ROWS)
        cap = lay.capacity
        c1 = int(lay.header[word])
        lo = self._read[j]
        if c1 - lo > cap:
            self.overrun += c1 - cap - lo
            lo = c1 - cap
        a, b = lo % cap, c1 % cap
        if c1 == lo:
            out = np.empty((0, _NCOL))
        elif a < b:
            out = lay.rows[j, a:b].copy()
        else:
            out = np.concatenate((lay.rows[j, a:], lay.rows[j, :b]))
        c2 = int(lay.header[word])
        if c2 - cap > lo:  # the writer came round while we copied: drop what it overwrote
            k = c2 - cap - lo
            self.overrun += k
            out = out[k:]
        self._read[j] = c1
        return out

    def take_faults(self) -> List[tuple]:
        """The FAULT frames since the last call: (host time s, node, cause code) each."""
        lay = self._lay
        c = int(lay.header[_H_FAULTS])
        lo = max(self._faults_read, c - _FAULT_CAP)
        out = [tuple(lay.faults[i % _FAULT_CAP]) for i in range(lo, c)]
        self._faults_read = c
        return [(t, int(n), int(code)) for t, n, code in out]


# -- the receiving process ----------------------------------------------------------------
class _Reader:
    """Frames from a python-can bus, and the socket's drops where they can be known."""

    def __init__(self, bus) -> None:
        self.bus = bus
        self.drops = -1

    def recv(self, timeout: float):
        return self.bus.recv(timeout=timeout)

    def poll_drops(self) -> None:
        pass


class _SocketcanReader(_Reader):
    """SocketCAN read with recvmsg for the kernel's drop count (SO_RXQ_OVFL)."""

    def __init__(self, bus) -> None:
        super().__init__(bus)
        from can.interfaces.socketcan.socketcan import dissect_can_frame
        self._dissect = dissect_can_frame
        self.sock = bus.socket
        self.sock.setsockopt(socket.SOL_SOCKET, _SO_RXQ_OVFL, 1)
        self.sock.setblocking(False)
        self._anc = socket.CMSG_SPACE(16) + socket.CMSG_SPACE(4)
        self.drops = 0

    def recv(self, timeout: float):
        import can
        try:
            cf, anc, flags, _ = self.sock.recvmsg(72, self._anc)
        except BlockingIOError:
            r, _, _ = select.select([self.sock], [], [], timeout)
            if not r:
                return None
            try:
                cf, anc, flags, _ = self.sock.recvmsg(72, self._anc)
            except BlockingIOError:
                return None
        ts = 0.0
        for level, kind, data in anc:
            if level != socket.SOL_SOCKET:
                continue
            if kind == _SO_TIMESTAMPNS and len(data) >= 16:
                s, ns = struct.unpack_from("@qq", data)
                ts = s + ns * 1e-9
            elif kind == _SO_RXQ_OVFL and len(data) >= 4:
                self.drops = struct.unpack_from("=I", data)[0]
        can_id, dlc, _, data = self._dissect(cf)
        return can.Message(timestamp=ts, arbitration_id=can_id & 0x1FFFFFFF,
                           is_extended_id=bool(can_id & 0x80000000),
                           is_remote_frame=bool(can_id & 0x40000000),
                           is_error_frame=bool(can_id & 0x20000000), dlc=dlc,
                           data=data[:dlc], check=False)


class _UdpReader(_Reader):
    """python-can's udp_multicast: the socket's drops from /proc/net/udp[6] (by inode)."""

    def __init__(self, bus) -> None:
        super().__init__(bus)
        self.inode = os.fstat(bus.fileno()).st_ino
        self.drops = 0
        self.poll_drops()

    def poll_drops(self) -> None:
        for path in ("/proc/net/udp", "/proc/net/udp6"):
            try:
                with open(path, encoding="ascii") as f:
                    next(f)
                    for line in f:
                        col = line.split()
                        if len(col) >= 13 and int(col[9]) == self.inode:
                            self.drops = int(col[12])
                            return
            except OSError:
                continue


def _raise_rcvbuf(bus, size: int) -> int:
    """The receive buffer raised to size bytes where permitted; the kernel's figure."""
    try:
        fd = bus.fileno()
    except (AttributeError, NotImplementedError):
        return 0
    if fd is None or fd < 0:
        return 0
    s = socket.socket(fileno=os.dup(fd))
    try:
        try:
            s.setsockopt(socket.SOL_SOCKET, _SO_RCVBUFFORCE, size)
        except OSError:
            try:
                s.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, size)
            except OSError:
                pass
        return s.getsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF)
    finally:
        s.close()


def _attach(name: str, size: int):
    """The parent's block, mapped without multiprocessing's resource tracker (which
    would unlink it when this process ends): /dev/shm/NAME on Linux."""
    fd = os.open(os.path.join("/dev/shm", name.lstrip("/")), os.O_RDWR)
    try:
        return mmap.mmap(fd, size)
    finally:
        os.close(fd)


def _run(cfg: dict) -> int:
    import numpy as np

    import can

    from . import protocol
    nodes = cfg["nodes"]
    capacity = cfg["capacity"]
    channel, interface = cfg["channel"], cfg["interface"]
    buf = _attach(cfg["shm"], _Layout.size(len(nodes), capacity))
    lay = _Layout(np, buf, len(nodes), capacity)
    h = lay.header
    try:
        try:
            bus = can.Bus(channel=channel, interface=interface,
                          can_filters=protocol.RECEIVE_FILTERS, **cfg["bus_kwargs"])
        except (can.CanError, OSError, ValueError, ImportError, TypeError) as e:
            print(f"error: cannot open {interface} interface {channel!r}: {e}", flush=True)
            return 1
        try:
            h[_H_RCVBUF] = _raise_rcvbuf(bus, cfg["rcvbuf_bytes"])
            if interface == "socketcan":
                reader: _Reader = _SocketcanReader(bus)
            elif interface == "udp_multicast":
                reader = _UdpReader(bus)
            else:
                reader = _Reader(bus)
            h[_H_DROPS] = reader.drops
            h[_H_STATE] = _ST_LISTENING
            print("listening", flush=True)
            _loop(np, lay, nodes, reader, protocol, can)
        finally:
            bus.shutdown()
    finally:
        h[_H_CPU_NS] = time.process_time_ns()
        h[_H_STATE] = _ST_ENDED
        del h
        lay = None  # noqa: F841 - the views go before the mapping is closed
        try:
            buf.close()
        except BufferError:
            pass  # a view still held: the process ends anyway
    return 0


def _loop(np, lay: _Layout, nodes, reader: _Reader, protocol, can) -> None:
    h = lay.header
    rows = lay.rows
    mask = lay.capacity - 1
    index = {n: j for j, n in enumerate(nodes)}
    nan = math.nan
    # per joint: last STATUS (mode, faults, tau_des, counter), last STATE (angle, vel, counter)
    mode = [0] * len(nodes)
    faults = [0] * len(nodes)
    tau_des = [nan] * len(nodes)
    angle = [nan] * len(nodes)
    vel = [nan] * len(nodes)
    st_ctr: List[Optional[int]] = [None] * len(nodes)
    ss_ctr: List[Optional[int]] = [None] * len(nodes)
    w_rows = [lay.joint(j, _J_ROWS) for j in range(len(nodes))]
    n_rows = [0] * len(nodes)
    prefix = protocol.COMMAND_PREFIX
    decode = protocol.decode
    monotonic = time.monotonic
    next_poll = 0.0
    stopping = False
    received = 0
    while True:
        if h[_H_STOP] and not stopping:
            stopping = True  # read what the socket still holds, then end
        try:
            msg = reader.recv(0.0 if stopping else 0.05)
        except (can.CanError, OSError, ValueError):
            h[_H_ERRORS] += 1
            if stopping:
                break
            time.sleep(0.05)
            continue
        now = monotonic()
        if msg is None:
            reader.poll_drops()
            h[_H_DROPS] = reader.drops
            h[_H_CPU_NS] = time.process_time_ns()
            if stopping:
                break
            continue
        received += 1
        h[_H_RECEIVED] = received
        if now >= next_poll:
            next_poll = now + 0.25
            reader.poll_drops()
            h[_H_DROPS] = reader.drops
            h[_H_CPU_NS] = time.process_time_ns()
        if not msg.is_extended_id or (msg.arbitration_id & ~0x7FF) != prefix:
            continue
        dec = decode(msg)
        if dec is None:
            continue
        h[_H_DECODED] += 1
        j = index.get(dec.node)
        if j is None:
            continue
        f = dec.fields
        name = dec.name
        if name == "STATE":
            c = f["counter"]
            if st_ctr[j] is not None:
                h[lay.joint(j, _J_STATE_LOST)] += (c - st_ctr[j] - 1) & 0x0F
            st_ctr[j] = c
            angle[j], vel[j] = f["angle"], f["velocity"]
            h[lay.joint(j, _J_STATE)] += 1
        elif name == "STATUS":
            c = f["counter"]
            if ss_ctr[j] is not None:
                h[lay.joint(j, _J_STATUS_LOST)] += (c - ss_ctr[j] - 1) & 0xFF
            ss_ctr[j] = c
            mode[j], faults[j], tau_des[j] = f["mode"], f["fault"], f["tau_des"]
            h[lay.joint(j, _J_STATUS)] += 1
        elif name == "FAULT":
            k = int(h[_H_FAULTS])
            lay.faults[k % _FAULT_CAP] = (now, dec.node, f["code"])
            h[_H_FAULTS] = k + 1
            h[lay.joint(j, _J_FAULT)] += 1
            continue
        else:
            continue
        i = n_rows[j]
        rows[j, i & mask] = (now, tau_des[j], f["tau_a"], angle[j], vel[j], mode[j], faults[j])
        n_rows[j] = i + 1
        h[w_rows[j]] = i + 1  # after the row: the reader trusts the rows below the count


if __name__ == "__main__":
    sys.exit(_run(json.loads(sys.argv[1])))
