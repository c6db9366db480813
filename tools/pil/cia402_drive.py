# SPDX-License-Identifier: Apache-2.0
"""cia402_drive.py - the CiA 402 board image on QEMU with a CiA 402 drive on its bus.

The image is fja_stm32f405_cia402.elf as built (main_cia402.c: hal/cia402
on bxCAN1, the CANopen master of one drive in cyclic synchronous torque
mode), run by board_run.Board with the bxCAN transmit mailboxes holding
their frames until the bus is next idle (at the next tick's entry: at
1 Mbit/s the few frames of a tick leave in well under 1 ms).  Cia402Drive
is the drive on that bus, at its frames: what it answers reaches the image
as bxCAN delivers an 11-bit frame, through the receive interrupt (not a
stop, so not the urgent lane) into the CAN part's receive ring
(Board.receive).

The drive (CiA 301 / CiA 402, node cfg node_id):
  NMT           reset communication / reset node: the boot-up frame, then
                pre-operational; start: operational; stop; pre-operational
  SDO server    expedited upload and download of its object dictionary
                (0x1018:1..3 identity, 0x6076 rated torque, 0x6060 / 0x6061
                modes of operation and their display, 0x6072, 0x1006,
                0x1017, the PDOs' communication and mapping entries);
                an unknown object or a write of a read-only one is aborted
  heartbeat     every 0x1017 ms once that is written, its NMT state
  RPDO1         taken as mapped (0x1600), applied at the next SYNC
  SYNC          the controlword applied to the power state machine; then
                every event-driven TPDO (transmission type 254/255: on a
                change of its data, or its event timer 0x180n:5 elapsed),
                then every synchronous one (1..240: every n-th SYNC), each
                as mapped (0x1A0n) and on its COB-ID (0x180n:1) when valid:
                the image maps TPDO2 = statusword (event) and TPDO1 =
                0x6064 motor position, 0x60E4:1 joint position (every SYNC)
  power state machine (CiA 402, controlword bits 0..3 and 7):
                switch on disabled --shutdown--> ready to switch on
                --switch on--> switched on --enable operation--> operation
                enabled; disable operation, shutdown, disable voltage and
                quick stop back as CiA 402 gives them; statusword
                0x0250 / 0x0231 / 0x0233 / 0x0237 (quick stop active 0x0217)
The positions are the scenario's (board_run.scenario_inputs), at the drive's
counts per revolution: motor_cpr x gear_ratio per output revolution and
joint_cpr, times their signs.
"""
import struct

import board_run

# fja_hal_cia402_cfg_t's members this model uses, and their formats
CFG_FIELDS = {"node_id": "B", "vendor_id": "I", "product_code": "I", "revision": "I",
              "motor_cpr": "I", "motor_sign": "b", "joint_cpr": "I", "joint_sign": "b",
              "gear_ratio": "f", "rated_torque_mnm": "I", "heartbeat_producer_ms": "H",
              "status_event_ms": "H", "sync_period_us": "I"}
# fja_hal_cia402_phase_t, fja_hal_cia402_err_t, fja_hal_cia402_fault_cause_t, in their order
PHASES = ("IDLE", "STARTING", "RUNNING", "FAILED")
ERRORS = ("NONE", "BOOT_TIMEOUT", "IDENTITY", "SDO", "MODE", "SEND", "RATED_TORQUE")
FAULTS = ("NONE", "EMCY", "HEARTBEAT_LOST", "NMT_STATE", "REBOOT", "DRIVE_STATE", "STATUS_LOST",
          "SYNC_LOST")

NMT_STATE = {"pre-operational": 0x7F, "operational": 0x05, "stopped": 0x04}
# power states and their statuswords (bit 4 voltage enabled, bit 5 quick stop
# inactive, bit 9 remote)
STATUSWORD = {"switch on disabled": 0x0250, "ready to switch on": 0x0231,
              "switched on": 0x0233, "operation enabled": 0x0237,
              "quick stop active": 0x0217}
READ_ONLY = {0x1018, 0x6061, 0x6064, 0x60E4, 0x6041, 0x6076}
ABORT_NO_OBJECT, ABORT_READ_ONLY, ABORT_COMMAND = 0x06020000, 0x06010002, 0x05040001


def power_step(state, cw):
    """The power state machine's next state for controlword cw (CiA 402's
    transitions, their numbers in the comments)."""
    disable_voltage = cw & 0x82 == 0x00  # 0xxx xx0x
    quick_stop = cw & 0x86 == 0x02       # 0xxx x01x
    shutdown = cw & 0x87 == 0x06         # 0xxx x110
    switch_on = cw & 0x87 == 0x07        # 0xxx x111 (0xxx 0111: also disable operation)
    enable = cw & 0x8F == 0x0F           # 0xxx 1111
    if state == "switch on disabled":
        return "ready to switch on" if shutdown else state  # 2
    if disable_voltage:
        return "switch on disabled"  # 7, 9, 10, 12
    if state == "quick stop active":
        return "operation enabled" if enable else state  # 16
    if quick_stop:
        return "quick stop active" if state == "operation enabled" else "switch on disabled"
    if shutdown:
        return "ready to switch on"  # 6, 8
    if state == "ready to switch on" and switch_on:
        return "switched on"  # 3; enable operation follows at the next SYNC
    if state == "switched on" and enable:
        return "operation enabled"  # 4
    if state == "operation enabled" and switch_on and not enable:
        return "switched on"  # 5
    return state


class Cia402Drive:
    """A CiA 402 drive of the configuration cfg (CFG_FIELDS, the image's own
    dcfg).  identity_error: 0x1018:1 answers the vendor id + 1."""

    def __init__(self, cfg, identity_error=False):
        self.cfg = cfg
        n = self.node = cfg["node_id"]
        self.od = {(0x1018, 1): [cfg["vendor_id"] + (1 if identity_error else 0), 4],
                   (0x1018, 2): [cfg["product_code"], 4], (0x1018, 3): [cfg["revision"], 4],
                   (0x6076, 0): [cfg["rated_torque_mnm"], 4], (0x6060, 0): [0, 1],
                   (0x6061, 0): [0, 1], (0x6072, 0): [1000, 2], (0x1006, 0): [0, 4],
                   (0x1017, 0): [0, 2], (0x6040, 0): [0, 2], (0x6071, 0): [0, 2],
                   (0x6041, 0): [0, 2], (0x6064, 0): [0, 4], (0x60E4, 1): [0, 4]}
        for k in range(2):  # RPDO1..2, TPDO1..2: the pre-defined connection set
            for comm, cob in ((0x1400 + k, 0x200 + 0x100 * k + n),
                              (0x1800 + k, 0x180 + 0x100 * k + n)):
                self.od.update({(comm, 1): [cob, 4], (comm, 2): [255, 1], (comm, 5): [0, 2]})
                for sub in range(9):
                    self.od[(comm + 0x200, sub)] = [0, 1 if sub == 0 else 4]
        self.nmt = None  # not yet booted: the image resets it first
        self.state = "switch on disabled"
        self.now_ms = 0
        self.hb_ms = None
        self.syncs = 0
        self.rpdo = None
        self.sent = {}  # TPDO number: (data, ms) of its last transmission
        self.states = []  # the power state after each SYNC
        self.torques = []  # the target torque 0x6071 (per mille) each SYNC applied
        self.rpdo_bad = 0

    def value(self, index, sub=0):
        return self.od[(index, sub)][0]

    def positions(self, motor, joint):
        """The motor's and the joint's counts of the scenario (per output revolution at
        motor_cpr x gear_ratio, and at joint_cpr), as the drive reports them."""
        self.od[(0x6064, 0)][0] = (self.cfg["motor_sign"] * motor) & 0xFFFFFFFF
        self.od[(0x60E4, 1)][0] = (self.cfg["joint_sign"] * joint) & 0xFFFFFFFF

    def tick(self, frames, ms=1):
        """The frames the image put on the bus since the last call, in the
        bus's order, ms later than it: the frames the drive answers with, in
        its order."""
        out = []
        self.now_ms += ms
        for fid, dlc, data in frames:
            if fid == 0x000 and dlc == 2 and data[1] in (0, self.node):
                out += self._nmt(data[0])
            elif self.nmt is None:
                continue
            elif fid == 0x600 + self.node and dlc == 8:
                out.append((0x580 + self.node, 8, self._sdo(data)))
            elif fid == 0x080 and self.nmt == "operational":
                out += self._sync()
            elif self.nmt == "operational" and self._valid_cob(0x1400) == fid:
                self.rpdo = data
        period = self.value(0x1017)
        if self.nmt is not None and period:
            if self.hb_ms is None or self.now_ms - self.hb_ms >= period:
                self.hb_ms = self.now_ms
                out.append((0x700 + self.node, 1, bytes([NMT_STATE[self.nmt]])))
        return out

    def _nmt(self, cmd):
        if cmd in (0x81, 0x82):  # reset node, reset communication
            self.nmt, self.hb_ms = "pre-operational", None
            self.state = "switch on disabled"
            self.sent = {}
            return [(0x700 + self.node, 1, b"\0")]  # boot-up
        if self.nmt is not None:
            self.nmt = {0x01: "operational", 0x02: "stopped", 0x80: "pre-operational"}.get(
                cmd, self.nmt)
        return []

    def _sdo(self, d):
        cmd, index, sub = d[0], d[1] | d[2] << 8, d[3]

        def abort(code):
            return bytes([0x80, d[1], d[2], sub]) + struct.pack("<I", code)
        key = (index, sub)
        if cmd >> 5 == 2:  # initiate upload
            if key not in self.od:
                return abort(ABORT_NO_OBJECT)
            if key == (0x6061, 0):
                self.od[key][0] = self.value(0x6060)  # the mode display follows the mode
            v, n = self.od[key]
            return bytes([0x43 | (4 - n) << 2, d[1], d[2], sub]) + struct.pack("<I", v)
        if cmd >> 5 == 1 and cmd & 0x02:  # initiate download, expedited
            if key not in self.od:
                return abort(ABORT_NO_OBJECT)
            if index in READ_ONLY:
                return abort(ABORT_READ_ONLY)
            n = 4 - (cmd >> 2 & 3) if cmd & 1 else 4
            self.od[key][0] = int.from_bytes(d[4:4 + n], "little")
            return bytes([0x60, d[1], d[2], sub, 0, 0, 0, 0])
        return abort(ABORT_COMMAND)

    def _valid_cob(self, comm):
        cob = self.value(comm, 1)
        return None if cob & 0x80000000 else cob & 0x7FF

    def _mapped(self, mapping):
        """The (index, subindex, bytes) a PDO's mapping entries give."""
        out = [(e >> 16, e >> 8 & 0xFF, (e & 0xFF) // 8) for e in
               (self.value(mapping, s) for s in range(1, self.value(mapping, 0) + 1))]
        for index, sub, _ in out:
            if (index, sub) not in self.od:
                raise SystemExit("cia402_drive: 0x%04X maps 0x%04X:%d, which the drive does "
                                 "not have" % (mapping, index, sub))
        return out

    def _sync(self):
        self.syncs += 1
        if self.rpdo is not None:
            entries = self._mapped(0x1600)
            if sum(n for _, _, n in entries) == len(self.rpdo):
                pos = 0
                for index, sub, n in entries:
                    self.od[(index, sub)][0] = int.from_bytes(self.rpdo[pos:pos + n], "little")
                    pos += n
            else:
                self.rpdo_bad += 1
            self.rpdo = None
            self.state = power_step(self.state, self.value(0x6040))
        self.od[(0x6041, 0)][0] = STATUSWORD[self.state]
        self.states.append(self.state)
        self.torques.append(struct.unpack("<h", struct.pack("<H", self.value(0x6071)))[0])
        out = []
        for events in (True, False):  # the event-driven TPDOs first
            for k in range(2):
                cob, trans = self._valid_cob(0x1800 + k), self.value(0x1800 + k, 2)
                if cob is None or not (trans >= 254 if events else 1 <= trans <= 240):
                    continue
                data = b"".join(self.value(i, s).to_bytes(n, "little")
                                for i, s, n in self._mapped(0x1A00 + k))
                last = self.sent.get(k)
                timer = self.value(0x1800 + k, 5)
                due = (self.syncs % trans == 0) if not events else (
                    last is None or last[0] != data or timer and self.now_ms - last[1] >= timer)
                if due:
                    self.sent[k] = (data, self.now_ms)
                    out.append((cob, len(data), data))
        return out


def read_cfg(b, tools, image):
    """The image's parsed drive configuration (dcfg in main_cia402.c)."""
    off, size = board_run.member_offsets(tools, image, "fja_hal_cia402_cfg_t")
    if board_run.symbol_size(tools, image, "dcfg") != size:
        raise SystemExit("cia402_drive: `dcfg` is not an fja_hal_cia402_cfg_t")
    return b.read_members(tools, image, board_run.symbol(tools, image, "dcfg"),
                          "fja_hal_cia402_cfg_t", CFG_FIELDS)


def part_state(b, tools, image):
    """The image's hal/cia402 part (drive.part): its phase, start-up error and
    latched fault, by name, with the error's object and values (the enums
    are a byte each: the target's short enums)."""
    board_off, _ = board_run.member_offsets(tools, image, "fja_board_cia402_t")
    part_off, _ = board_run.member_offsets(tools, image, "fja_hal_cia402_t")
    part = board_run.symbol(tools, image, "drive") + board_off["part"]
    st = b.read_members(tools, image, part, "fja_hal_cia402_t", {"phase": "B"})
    err = b.read_members(tools, image, part + part_off["error"], "fja_hal_cia402_error_t",
                         {"err": "B", "index": "H", "subindex": "B", "expected": "I", "got": "I",
                          "abort_code": "I", "result": "i"})
    fault = b.read_members(tools, image, part + part_off["fault"], "fja_hal_cia402_fault_t",
                           {"cause": "B"})
    return {"phase": PHASES[st["phase"]], "error": dict(err, err=ERRORS[err["err"]]),
            "fault": FAULTS[fault["cause"]]}


def describe_error(e):
    return "ERR_%s (0x%04X:%d, expected 0x%X, read 0x%X, abort code 0x%08X, result %d)" % (
        e["err"], e["index"], e["subindex"], e["expected"], e["got"], e["abort_code"], e["result"])


def run_scenario(qemu, tools, image, name, n_ticks, attribute, identity_error=False,
                 boot_ticks=200, enable_ticks=20):
    """Boot the CiA 402 image with the drive on its bus and run its ticks
    until hal/cia402 is RUNNING (at most boot_ticks), then the scenario's
    set-up (board_run.scenario_inputs: ticks 0 and 1) and its ticks until
    the drive is in operation enabled (at most enable_ticks more), then
    n_ticks of the scenario, counted.  Every tick is single-stepped, those
    not counted too: a tick run at full speed would stop at the watchpoints
    of its frames, QEMU's clock running on meanwhile, and the image's own
    deadline check (TIM5) would see it over its budget and latch the
    overrun fault.  Returns as board_run.run_scenario: (per-tick counts,
    frames sent, None, []); fails (SystemExit) when the start-up does not
    end RUNNING, the drive does not reach operation enabled or leaves it,
    or the part latches a fault."""
    b = board_run.Board(qemu, tools, image, hold_tx=True)
    try:
        cfg = read_cfg(b, tools, image)
        node = b.read_members(tools, image, board_run.symbol(tools, image, "app_cfg"),
                              "fja_app_cfg_t", {"can_node_id": "B"})["can_node_id"]
        if node != board_run.NODE:
            raise SystemExit("cia402_drive: the image's node is %d, the scenarios' %d" %
                             (node, board_run.NODE))
        drive = Cia402Drive(cfg, identity_error)
        motor_cpr = cfg["motor_cpr"] * cfg["gear_ratio"]
        seen, t, s = [0], [0], [None]  # bus frames taken, ticks, scenario ticks

        def on_tick():
            if s[0] is None:
                st = part_state(b, tools, image)
                if st["phase"] == "FAILED":
                    raise SystemExit("cia402_drive: the image's start-up FAILED at tick %d: %s" %
                                     (t[0], describe_error(st["error"])))
                if st["phase"] == "RUNNING":
                    print("  %-12s hal/cia402 RUNNING at tick %d" % (name, t[0]))
                    s[0] = 0
                elif t[0] >= boot_ticks:
                    raise SystemExit("cia402_drive: the image's start-up did not end in %d "
                                     "ticks (phase %s)" % (boot_ticks, st["phase"]))
            b.dev.bus_idle()
            frames = []
            if s[0] is not None:
                motor, joint, frames = board_run.scenario_inputs(name, s[0], cfg["joint_cpr"],
                                                                 motor_cpr)
                drive.positions(motor, joint)
                s[0] += 1
            answer = drive.tick(b.dev.bus[seen[0]:])
            seen[0] = len(b.dev.bus)
            b.dev.now_us = 1000 * (t[0] + 1)
            b.receive(answer + frames)
            t[0] += 1

        while s[0] is None or s[0] < board_run.SETUP_TICKS or drive.state != "operation enabled":
            if s[0] is not None and s[0] >= board_run.SETUP_TICKS + enable_ticks:
                raise SystemExit("cia402_drive: the drive did not reach operation enabled in %d "
                                 "ticks of the scenario (%s, controlword 0x%04X)" % (
                                     s[0], drive.state, drive.value(0x6040)))
            b.step_interrupt(on_tick, {})
            b.run_to_tick()
        first, enabled_at = len(drive.states), s[0]
        counts = []
        while len(counts) < n_ticks:
            counts += b.step_interrupt(on_tick, attribute)
            if len(counts) < n_ticks:
                b.run_to_tick()
        b.dev.bus_idle()
        drive.tick(b.dev.bus[seen[0]:], 0)
        if b.dev.tx_full:
            raise SystemExit("cia402_drive: scenario %s: %d sends found the three transmit "
                             "mailboxes full (the frame refused), the first after %d frames, "
                             "the mailboxes holding %s" % (
                                 name, len(b.dev.tx_full), b.dev.tx_full[0][0],
                                 ", ".join("0x%X" % f for f in b.dev.tx_full[0][1])))
        st = part_state(b, tools, image)
        left = [x for x in drive.states[first:] if x != "operation enabled"]
        torque = drive.torques[first:]
        if left or st["phase"] != "RUNNING" or st["fault"] != "NONE" or drive.rpdo_bad:
            raise SystemExit("cia402_drive: scenario %s: the drive left operation enabled (%s), "
                             "or the part is %s with fault %s, or %d RPDOs were not as mapped" %
                             (name, ", ".join(sorted(set(left))) or "no", st["phase"],
                              st["fault"], drive.rpdo_bad))
        print("  %-12s the drive in operation enabled from scenario tick %d on, counted from %d "
              "to %d; %d SYNCs, target torque 0x6071 %d to %d per mille; the part %s, no fault" %
              ("", enabled_at - 1, enabled_at, s[0] - 1, drive.syncs, min(torque), max(torque),
               st["phase"]))
        return counts, list(b.dev.tx), None, []
    finally:
        b.close()
