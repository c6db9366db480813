# SPDX-License-Identifier: Apache-2.0
"""A fake joint that answers on a python-can bus as the firmware's application does.

For tests and examples without hardware: ``FakeJoint("sim", node=1)`` opens
python-can's virtual channel "sim" and serves node 1 there, and
``fja.Bus("sim", interface="virtual")`` talks to it.  It follows
firmware/app (fja_app_cmd.c, fja_app.c) in what a host can see:

* a 1 kHz tick on the host clock; the frames a host sent are applied on the
  tick their timestamps fall in, so the fake's own scheduling does not move
  the command watchdog;
* SET_MODE (refused while a fault is latched: ERROR REJECTED / STATE),
  SET_TORQUE, SET_IMPEDANCE, CLEAR_FAULT (back to DISABLED), SET_STRUCTURE,
  HEARTBEAT; a STATUS frame every telemetry_div ticks; a STATE frame every
  state_div ticks and, with state_reply, on each tick that took a
  SET_TORQUE / SET_IMPEDANCE (one per tick);
* the command watchdog: command_timeout_ticks without an accepted command in
  an active mode or while identifying latches WATCHDOG (FAULT frame, value
  the ticks);
* ERROR frames with the C decoder's reasons: DLC, RTR, NONFINITE, RANGE,
  REJECTED with the application's error, BROADCAST;
* FAULT frames, one per latching cause (trip() latches any cause);
* parameters by the table of fja.params (PARAM_READ/WRITE/CMD, PARAM_VALUE,
  refusals as the firmware's), with a "flash" holding the last save;
* ARM_IDENT then START_IDENT (grounded joint only): IDENT_LOG every tick;
  ARM_IDENT then START_CAL: a calibration that ends DONE after cal_s
  seconds with coefficients staged;
* GET_VERSION answered with VERSION, as fja_node does.

What it is not: a plant.  The torque follows the desired torque through a
5 ms lag; the joint angle is a scripted wearer motion (``wearer_angle``)
that the impedance mode's spring acts on and that ZERO_TORQUE leaves a
small residual torque of; the parameter values are not the firmware's
defaults except those listed in FAKE_DEFAULTS (the others read 0).
"""
from __future__ import annotations

import math
import sys
import threading
import time
from typing import Callable, Dict, List, Optional

import can

from . import params as P
from . import protocol
from .protocol import (AppError, CalState, CanError, FaultBit, FaultCause, Mode, StatusBit,
                       database)

__all__ = ["FakeJoint", "FAKE_DEFAULTS", "stream", "main"]

TICK_S = 0.001

#: Parameter values the fake starts with (others are 0): the firmware's where it matters.
FAKE_DEFAULTS: Dict[str, float] = {
    "ctrl.design.period_s": 0.001, "ctrl.gear_ratio": 100.0,
    "ctrl.torque_constant_nm_a": 0.0603, "ctrl.current_max_a": 6.0,
    "ctrl.tau_des_max_nm": 30.0, "ctrl.deflection_max_rad": 0.25,
    "ctrl.velocity_max_rad_s": 12.0, "ctrl.imp_stiffness_max_nm_rad": 100.0,
    "ctrl.imp_damping_max_nms": 5.0, "ctrl.blend_s": 0.05,
    "motor_enc.modulus": 1 << 32, "motor_enc.counts_per_rev": 409600.0,
    "motor_enc.direction": 1, "joint_enc.modulus": 16384,
    "joint_enc.counts_per_rev": 16384.0, "joint_enc.direction": 1, "stale_ticks": 3,
    "telemetry_div": 10, "command_timeout_ticks": 100, "joint_speed_max_rad_s": 30.0,
    "dob_max_nm": 35.0, "deadline_miss_limit": 3, "arm_window_ticks": 2000,
    "joint_grounded": 0,
}

_COMMANDS = {m.function: m for m in database.messages.values() if m.sender == "HOST"}
_NO_BROADCAST = {"ARM_IDENT", "START_IDENT", "START_CAL", "PARAM_WRITE", "PARAM_CMD"}
_ENUM_MAX = {("SET_MODE", "mode"): 3, ("SET_STRUCTURE", "structure"): 2,
             ("START_IDENT", "kind"): 1, ("PARAM_CMD", "op"): 3}


def _ctrl_bit(cause: FaultCause) -> FaultBit:
    if cause in (FaultCause.ENC_MOTOR, FaultCause.ENC_JOINT, FaultCause.SENSOR,
                 FaultCause.DRIVE_PDO):
        return FaultBit.SENSOR
    if cause == FaultCause.DEFLECTION:
        return FaultBit.DEFLECTION
    if cause == FaultCause.VELOCITY:
        return FaultBit.VELOCITY
    return FaultBit.EXTERNAL


class _Refused(Exception):
    def __init__(self, reason: CanError, app_err: int = 0) -> None:
        self.reason = reason
        self.app_err = app_err


class FakeJoint:
    """One fake node on a python-can channel (see the module text).

    node: 1..63; channel / interface: where (python-can virtual by default);
    has_store: whether PARAM_* of the record work (fja_node --flash) or are
    refused with STATE; grounded: joint_grounded (identification and
    calibration may be armed); telemetry_div, command_timeout_ticks,
    state_div, state_reply: the running configuration's (a timeout of 0
    turns the watchdog off, with STATUS WARN);
    cal_s: how long a calibration takes here, s; wearer_angle: t -> rad;
    can_bus: an open python-can bus to send on instead of opening channel (not
    shut down by close()); start: False leaves the tick to the caller (tick()).
    """

    def __init__(self, channel: str = "fja-fake", node: int = 1, *,
                 interface: str = "virtual", has_store: bool = True, grounded: bool = False,
                 telemetry_div: int = 10, command_timeout_ticks: int = 100,
                 state_div: int = 0, state_reply: bool = False,
                 cal_s: float = 0.2,
                 wearer_angle: Optional[Callable[[float], float]] = None,
                 can_bus: Optional[can.BusABC] = None, start: bool = True) -> None:
        if not 1 <= node <= 63:
            raise ValueError("node is 1..63")
        self.node = node
        self._own_bus = can_bus is None
        self.bus = can.Bus(channel=channel, interface=interface) if can_bus is None else can_bus
        self.has_store = has_store
        self.cal_s = cal_s
        self.wearer_angle = wearer_angle or (lambda t: 0.4 * math.sin(2 * math.pi * 0.5 * t))
        d = dict(FAKE_DEFAULTS, can_node_id=node, telemetry_div=telemetry_div,
                 command_timeout_ticks=command_timeout_ticks, joint_grounded=int(grounded),
                 state_div=state_div, state_reply=int(state_reply))
        self.defaults = {p.index: 0 for p in P.record()}
        for name, v in d.items():
            p = P.by_name(name)
            self.defaults[p.index] = p.to_bits(v)
        self.running = dict(self.defaults)  #: the configuration in use (bits by index)
        self.staged = dict(self.defaults)  #: what PARAM_WRITE edits
        self.flash: Optional[Dict[int, int]] = None  #: the last saved record
        self.saves = 0
        # state
        self.ticks = 0
        self.mode = Mode.DISABLED
        self.tau_cmd_nm = 0.0
        self.imp = (0.0, 0.0, 0.0, 0.0)
        self.tau_a_nm = 0.0
        self.tau_des_nm = 0.0
        self.causes: Dict[int, bool] = {}
        self.fault_bits = 0
        self.fault_count = {c.value: 0 for c in FaultCause}
        self.since_command = 0
        self.arm_left = 0
        self.ident_left = 0
        self.ident_current = 0.0
        self.motor_count = 0
        self.cal_state = CalState.IDLE
        self.cal_left = 0
        self.save_pending = False
        self.rejected = 0
        self.counter = 0
        self.clipped = False
        self.imp_clipped = False
        self.countdown = self._cfg("telemetry_div")
        self.state_countdown = self._cfg("state_div")
        self.state_counter = 0
        self.state_due = False
        self.theta = 0.0
        self.omega = 0.0
        self.received: List[can.Message] = []  #: every frame addressed to this node
        self.sent: List[can.Message] = []  #: every frame the fake sent
        self._t0 = time.time()
        self._lock = threading.RLock()
        self._stop = threading.Event()
        self._thread: Optional[threading.Thread] = None
        if start:
            self.start()

    # -- configuration ---------------------------------------------------------------
    def _cfg(self, name: str):
        p = P.by_name(name)
        return p.from_bits(self.running[p.index])

    @property
    def faulted(self) -> bool:
        return self.fault_bits != 0

    @property
    def warnings(self) -> int:
        return (1 if self._cfg("command_timeout_ticks") == 0 else 0) | (
            2 if self._cfg("deadline_miss_limit") == 0 else 0)

    # -- thread ------------------------------------------------------------------------
    def start(self) -> None:
        self._t0 = time.time()
        self._thread = threading.Thread(target=self._run, name=f"fja-fake-{self.node}",
                                        daemon=True)
        self._thread.start()

    def close(self) -> None:
        self._stop.set()
        if self._thread is not None:
            self._thread.join(timeout=2.0)
        if self._own_bus:
            self.bus.shutdown()

    def __enter__(self) -> "FakeJoint":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def _tick_time(self, n: int) -> float:
        return self._t0 + n * TICK_S

    def _run(self) -> None:
        while not self._stop.is_set():
            msg = self.bus.recv(timeout=0.002)
            with self._lock:
                if msg is not None:
                    ts = msg.timestamp or time.time()
                    while self._tick_time(self.ticks + 1) <= ts:
                        self._tick()
                    self._frame(msg)
                now = time.time()
                while self._tick_time(self.ticks + 1) <= now:
                    self._tick()

    def _send(self, name: str, /, **values) -> None:
        frame = protocol.encode(name, self.node, **values)
        self.sent.append(frame)
        try:
            self.bus.send(frame)
        except can.CanError:
            pass

    # -- supervision -------------------------------------------------------------------
    def trip(self, cause: FaultCause, value: float = 0.0) -> None:
        """Latch a cause as the supervision does: zero current, one FAULT frame."""
        with self._lock:
            cause = FaultCause(cause)
            self.fault_bits |= _ctrl_bit(cause)
            if self.causes.get(cause.value):
                return
            self.causes[cause.value] = True
            self.fault_count[cause.value] += 1
            self.ident_left = 0
            if self.cal_state == CalState.RUNNING:
                self.cal_state = CalState.ABORTED
            self._send("FAULT", code=cause.value, tick=self.ticks & 0xFFFFFF, value=value)

    # -- one tick ----------------------------------------------------------------------
    def tick(self) -> None:
        """One 1 kHz tick, for a caller that runs the clock (start=False)."""
        with self._lock:
            self._tick()

    def _tick(self) -> None:
        self.ticks += 1
        self.since_command += 1
        timeout = self._cfg("command_timeout_ticks")
        if (timeout != 0 and self.since_command >= timeout
                and (self.mode != Mode.DISABLED or self.ident_left > 0)):
            self.trip(FaultCause.WATCHDOG, float(self.since_command))
        if self.arm_left > 0:
            self.arm_left -= 1
        t = self.ticks * TICK_S
        theta = self.wearer_angle(t)
        omega = (theta - self.wearer_angle(t - TICK_S)) / TICK_S
        self.theta, self.omega = theta, omega
        lim = self._cfg("ctrl.tau_des_max_nm")
        self.clipped = False
        self.imp_clipped = False
        if self.faulted or self.mode in (Mode.DISABLED, Mode.ZERO_TORQUE):
            want = 0.0
        elif self.mode == Mode.TORQUE:
            want = self.tau_cmd_nm
        else:
            sp, k, b, off = self.imp
            kmax = self._cfg("ctrl.imp_stiffness_max_nm_rad")
            bmax = self._cfg("ctrl.imp_damping_max_nms")
            self.imp_clipped = k > kmax or b > bmax
            want = min(k, kmax) * (sp - theta) - min(b, bmax) * omega + off
        if abs(want) > lim:
            want = math.copysign(lim, want)
            self.clipped = True
        self.tau_des_nm = want
        self.tau_a_nm += (want - self.tau_a_nm) * (TICK_S / 0.005)
        residual = 0.0
        if not self.faulted and self.mode == Mode.ZERO_TORQUE:
            residual = 0.05 * omega  # what transparency leaves of the wearer's motion
        if self.ident_left > 0:
            self.motor_count += int(round(self.ident_current * 40.0))
            self._send("IDENT_LOG", motor_count=_i32(self.motor_count),
                       joint_count=0, current=self.ident_current)
            self.ident_left -= 1
        if self.cal_state == CalState.RUNNING:
            self.cal_left -= 1
            if self.cal_left <= 0:
                self.cal_state = CalState.DONE
                self.mode = Mode.DISABLED
                if self.has_store and not self.save_pending:
                    for i in range(8):
                        for arr, v in (("cos", 1.5 / (i + 1)), ("sin", -0.75 / (i + 1))):
                            p = P.by_name(f"joint_cal.{arr}_counts[{i}]")
                            self.staged[p.index] = p.to_bits(v)
        if self.save_pending:
            self.save_pending = False
            self.flash = dict(self.staged)
            self.saves += 1
            self._send("PARAM_VALUE", index=protocol.PARAM_NO_INDEX, op=protocol.ParamOp.SAVE,
                       result=0, value=0)
        div = self._cfg("telemetry_div")
        if div:
            if self.countdown <= 1:
                self.countdown = div
                self._status(self.tau_a_nm + residual)
            else:
                self.countdown -= 1
        state_now, self.state_due = self.state_due, False
        sdiv = self._cfg("state_div")
        if sdiv:
            if self.state_countdown <= 1:
                self.state_countdown = sdiv
                state_now = True
            else:
                self.state_countdown -= 1
        if state_now:
            self._state(self.tau_a_nm + residual)

    def _state(self, tau_a: float) -> None:
        nm_per_a = self._cfg("ctrl.gear_ratio") * self._cfg("ctrl.torque_constant_nm_a")
        current = 0.0 if self.faulted or nm_per_a <= 0 else self.tau_des_nm / nm_per_a
        sat = protocol.saturate_i16_field
        self._send("STATE", angle=sat("STATE", "angle", self.theta),
                   velocity=sat("STATE", "velocity", self.omega),
                   tau_a=sat("STATE", "tau_a", tau_a), current=sat("STATE", "current", current),
                   counter=self.state_counter & 0x0F)
        self.state_counter += 1

    def _status(self, tau_a: float) -> None:
        bits = (StatusBit.FAULTED if self.faulted else 0) | (
            StatusBit.WARN if self.warnings else 0) | (
            StatusBit.IDENT if self.ident_left > 0 else 0) | (
            StatusBit.TAU_DES_CLIPPED if self.clipped else 0) | (
            StatusBit.IMP_CLIPPED if self.imp_clipped else 0)
        self._send("STATUS", mode=int(self.mode), status=int(bits), fault=self.fault_bits,
                   counter=self.counter & 0xFF,
                   tau_a=protocol.saturate_i16_field("STATUS", "tau_a", tau_a),
                   tau_des=protocol.saturate_i16_field("STATUS", "tau_des", self.tau_des_nm))
        self.counter += 1

    # -- one received frame ------------------------------------------------------------
    def _frame(self, msg: can.Message) -> None:
        ident = msg.arbitration_id
        if not msg.is_extended_id or ident > 0x1FFFFFFF:
            return  # an 11-bit frame (CANopen: SYNC, PDOs, ...) is never a command
        node = ident & 0x3F
        fn = (ident >> 6) & 0x1F
        m = _COMMANDS.get(fn)
        if node not in (self.node, 0) or m is None or (ident & ~0x7FF) != m.prefix:
            return  # another device's traffic: silence
        if m.name == "GET_VERSION":
            self._send("VERSION", major=0, minor=1, patch=0, link_version=2)
            return
        self.received.append(msg)
        try:
            if msg.is_remote_frame:
                raise _Refused(CanError.RTR)
            if msg.dlc != m.dlc:
                raise _Refused(CanError.DLC)
            f = m.decode(bytes(msg.data)[: msg.dlc])
            for name, sig in m.signals.items():
                if sig.is_float and not math.isfinite(f[name]):
                    raise _Refused(CanError.NONFINITE)
                if (m.name, name) in _ENUM_MAX and f[name] > _ENUM_MAX[(m.name, name)]:
                    raise _Refused(CanError.RANGE)
            if m.name == "PARAM_CMD" and f["op"] == 0:
                raise _Refused(CanError.RANGE)
            if m.name == "ARM_IDENT" and (f["key"] != protocol.ARM_KEY or f["node"] != self.node):
                raise _Refused(CanError.RANGE)
            if node == 0 and m.name in _NO_BROADCAST:
                raise _Refused(CanError.BROADCAST)
            err = self._command(m.name, f)
            if err != AppError.OK:
                raise _Refused(CanError.REJECTED, err)
        except _Refused as r:
            self.rejected += 1
            self._send("ERROR", reason=r.reason.value, function=fn, app_err=int(r.app_err),
                       reject_count=self.rejected & 0xFF)
            return
        self.since_command = 0

    def _command(self, name: str, f: Dict[str, float]) -> int:
        S = AppError.STATE
        running = self.ident_left > 0 or self.cal_state == CalState.RUNNING
        if name == "SET_MODE":
            mode = Mode(f["mode"])
            if mode != Mode.DISABLED and (running or self.save_pending or self.faulted):
                return S
            self.mode = mode
            if mode == Mode.DISABLED:
                self.ident_left = 0
                if self.cal_state == CalState.RUNNING:
                    self.cal_state = CalState.STOPPED
        elif name == "SET_TORQUE":
            self.tau_cmd_nm = f["tau_des"]
            self.state_due = self.state_due or bool(self._cfg("state_reply"))
        elif name == "SET_IMPEDANCE":
            self.imp = (f["setpoint"], f["stiffness"], f["damping"], f["tau_offset"])
            self.state_due = self.state_due or bool(self._cfg("state_reply"))
        elif name == "CLEAR_FAULT":
            self.causes.clear()
            self.fault_bits = 0
            self.mode = Mode.DISABLED
        elif name in ("SET_STRUCTURE", "HEARTBEAT"):
            pass
        elif name == "STOP_IDENT":
            self.ident_left = 0
        elif name == "ARM_IDENT":
            if not self._ident_allowed():
                return S
            self.arm_left = self._cfg("arm_window_ticks")
        elif name == "START_IDENT":
            if not self._ident_allowed() or self.arm_left == 0:
                return S
            amp, bias = f["amplitude"], f["bias"]
            if amp <= 0 or abs(bias) + amp > 0.5 * self._cfg("ctrl.current_max_a"):
                return AppError.RANGE
            if f["duration"] <= 0:
                return AppError.RANGE
            self.arm_left = 0
            self.ident_left = int(round(f["duration"] / TICK_S))
            self.ident_current = amp + bias
        elif name == "START_CAL":
            if not self._ident_allowed() or self.arm_left == 0:
                return S
            sp = f["speed"]
            if (sp != 0 and not 0.01 <= abs(sp) <= 1.0) or f["revolutions"] > 16:
                return AppError.RANGE
            self.arm_left = 0
            self.cal_state = CalState.RUNNING
            self.cal_left = max(1, int(self.cal_s / TICK_S))
            self.mode = Mode.IMPEDANCE
        elif name in ("PARAM_READ", "PARAM_WRITE", "PARAM_CMD"):
            return self._param(name, f)
        return AppError.OK

    def _ident_allowed(self) -> bool:
        return (bool(self._cfg("joint_grounded")) and self.mode == Mode.DISABLED
                and not self.faulted and self.ident_left == 0
                and self.cal_state != CalState.RUNNING and not self.save_pending)

    def _param(self, name: str, f: Dict[str, float]) -> int:
        if name == "PARAM_READ":
            i = int(f["index"])
            if i - P.INDEX_FAULT_COUNT in self.fault_count:  # one per FaultCause
                v = self.fault_count[i - P.INDEX_FAULT_COUNT]
            elif i == P.INDEX_FAULT_COUNT:
                v = 0  # FJA_APP_FAULT_NONE's counter
            elif i == P.INDEX_BOOT:
                v = 0
            elif i == P.INDEX_WARNINGS:
                v = self.warnings
            elif i == P.INDEX_CAL_STATE:
                v = int(self.cal_state)
            elif not self.has_store:
                return AppError.STATE
            elif i not in self.staged:
                return AppError.RANGE
            else:
                v = self.staged[i]
            self._send("PARAM_VALUE", index=i, op=protocol.ParamOp.READ, result=0, value=v)
            return AppError.OK
        if not self.has_store or self.save_pending:
            return AppError.STATE
        if name == "PARAM_WRITE":
            i, v = int(f["index"]), int(f["value"])
            if i not in self.staged:
                return AppError.RANGE
            p = P.by_index(i)
            if p.type != "F32":  # float bits are taken as they come (checked on save)
                try:
                    if p.to_bits(p.from_bits(v)) != v:
                        return AppError.RANGE
                except ValueError:
                    return AppError.RANGE
            self.staged[i] = v
            self._send("PARAM_VALUE", index=i, op=protocol.ParamOp.WRITE, result=0, value=v)
            return AppError.OK
        op = int(f["op"])
        if op == 1:  # SAVE: answered when done (the next tick here)
            if self.mode != Mode.DISABLED or self.ident_left > 0:
                return AppError.STATE
            self.save_pending = True
            return AppError.OK
        if op == 2:
            self.staged = dict(self.defaults)
            code = protocol.ParamOp.RESTORE
        else:
            self.staged = dict(self.running)
            code = protocol.ParamOp.REVERT
        self._send("PARAM_VALUE", index=protocol.PARAM_NO_INDEX, op=code, result=0, value=0)
        return AppError.OK


def _i32(v: int) -> int:
    v &= 0xFFFFFFFF
    return v - (1 << 32) if v >> 31 else v


def stream(can_bus: can.BusABC, nodes: List[int], duration_s: float, *, state_div: int = 1,
           telemetry_div: int = 10) -> List[FakeJoint]:
    """Fake joints streaming on can_bus for duration_s: each ticks at 1 kHz on the host
    clock (late ticks are caught up at once), sending STATUS every telemetry_div ticks
    and STATE every state_div ticks; nothing is read (no commands).  Returns the
    fakes, whose ``sent`` holds every frame."""
    fakes = [FakeJoint(node=n, can_bus=can_bus, state_div=state_div,
                       telemetry_div=telemetry_div, start=False) for n in nodes]
    t0 = time.monotonic()
    ticks = 0
    end = int(round(duration_s / TICK_S))
    while ticks < end:
        due = min(end, int((time.monotonic() - t0) / TICK_S))
        while ticks < due:
            for f in fakes:
                f.tick()
            ticks += 1
        time.sleep(TICK_S / 4)
    return fakes


def main(argv: Optional[List[str]] = None) -> int:
    """``python3 -m fja.fake``: fake joints streaming (the sending side of a view's bench)."""
    import argparse
    ap = argparse.ArgumentParser(prog="python3 -m fja.fake", description=main.__doc__)
    ap.add_argument("nodes", nargs="+", type=int, help="node ids 1..63")
    ap.add_argument("--iface", required=True, help="python-can channel (udp_multicast: the group)")
    ap.add_argument("--interface", default="udp_multicast", help="python-can interface type")
    ap.add_argument("--port", type=int, default=None, help="udp_multicast: the UDP port")
    ap.add_argument("--duration-s", type=float, default=10.0)
    ap.add_argument("--state-div", type=int, default=1, help="STATE every N ticks")
    ap.add_argument("--telemetry-div", type=int, default=10, help="STATUS every N ticks")
    a = ap.parse_args(argv)
    kw = {} if a.port is None else {"port": a.port}
    try:
        bus = can.Bus(channel=a.iface, interface=a.interface, **kw)
    except (can.CanError, OSError, ValueError, ImportError) as e:
        print(f"fja.fake: cannot open {a.interface} interface {a.iface!r}: {e}", file=sys.stderr)
        return 1
    try:
        w0 = time.monotonic()
        fakes = stream(bus, a.nodes, a.duration_s, state_div=a.state_div,
                       telemetry_div=a.telemetry_div)
        dt = time.monotonic() - w0
    finally:
        bus.shutdown()
    total = 0
    for f in fakes:
        names = [database.by_function((m.arbitration_id >> 6) & 0x1F).name for m in f.sent]
        total += len(names)
        print(f"node {f.node}: sent STATE {names.count('STATE')} STATUS "
              f"{names.count('STATUS')} in {f.ticks} ticks")
    print(f"{total} frames in {dt:.3f} s: {total / dt:.0f} frames per second sent")
    return 0


if __name__ == "__main__":
    sys.exit(main())
