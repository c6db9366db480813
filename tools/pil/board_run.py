# SPDX-License-Identifier: Apache-2.0
"""board_run.py - run the board image itself on QEMU's netduinoplus2 and count its ticks.

The image is the flashed one (fja_stm32f405.elf), not rebuilt and not
patched.  QEMU does not model the RCC, the flash interface, bxCAN or the
encoder sensors, so the peripherals the image polls are modelled here, at
the register boundary, through the gdbstub: a watchpoint stops the core
before each access to such a register; a load is single-stepped and its
destination register given the modelled value, a store's source register
updates the model.  Everything else (the code, RAM, the timers QEMU does
model, the NVIC) is the emulator's.  Under -icount shift=0 QEMU advances
its clock 1 ns per instruction and clocks the timers at 1 GHz, so TIM5, the
board's own cycle counter (84 MHz on the board), counts instructions: the
tick's own measurement, board.last_cycles, is read from RAM after every
tick.

Modelled registers:
  RCC CR, CFGR      HSE and PLL ready, the PLL selected
  FLASH ACR         5 wait states, caches and prefetch on
  CAN1 MCR, MSR     INAK follows INRQ, SLAK follows SLEEP
  CAN1 TSR          every transmit mailbox empty (a frame leaves at once), or
                    with Board(..., hold_tx=True) each mailbox full from its
                    TXRQ until the bus is next idle (Peripherals.bus_idle:
                    the frames leave in the order MCR.TXFP gives)
  CAN1 RF0R, RX[0]  the FIFO 0 of received frames the scenario injects;
  CAN1 TX[0..2]     writes to the mailboxes (TIR, TDTR, TDLR, TDHR) give the
                    frames sent
  TIM2 CNT          the microsecond clock: 1000 us per tick, whenever QEMU
                    runs the tick (its STM32 timer model does not reload at
                    the period, so TIM4 interrupts come at irregular times)
  TIM3 CNT          the motor encoder's count
  SPI1 DR           the joint sensor's (AS5047P) answer: the angle, even parity
  or, with a BiSS-C joint (Board(..., joint=StoredJoint(bits, record))):
  SPI1 SR, DR       the SPI's transmit buffer, shift register, receive buffer
                    and OVR, and the sensor's frame on SL (BissSensor): Ack,
                    Start, CDS, the position, nE, nW, the CRC-6, the timeout
  flash, sectors 1-2  a parameter record (the board's stored configuration),
                    written into the emulated flash before the core starts
QEMU's gdbstub writes RAM but not device registers, so received frames go
into the CAN part's receive ring in RAM (what its interrupt would push), and
the ticks come from the image's own TIM4 at 1 kHz of emulated time.  Where
the receive interrupt itself is under test (stop_during_tick), the frame
goes into the modelled FIFO and the core is made to pend CAN1_RX0 by one
of the image's own store instructions (Board.core_store).
"""
import functools
import math
import re
import socket
import struct
import subprocess

from gdb_remote import Remote

RCC_CR, RCC_CFGR = 0x40023800, 0x40023808
FLASH_ACR = 0x40023C00
CAN = 0x40006400
NVIC_IPR = 0xE000E400  # interrupt priority registers, a byte per interrupt
NVIC_ISPR0 = 0xE000E200  # set-pending, interrupts 0..31
IRQ_CAN1_RX0, IRQ_CAN1_SCE, IRQ_TIM4 = 20, 22, 30  # NVIC interrupt numbers (RM0090)
CAN_MCR, CAN_MSR, CAN_TSR, CAN_RF0R = CAN, CAN + 4, CAN + 8, CAN + 0xC
CAN_TI0R, CAN_TDT0R, CAN_TDL0R = CAN + 0x180, CAN + 0x184, CAN + 0x188
CAN_MAILBOXES = 3  # transmit mailboxes: TIR, TDTR, TDLR, TDHR at CAN + 0x180 + 16 * n
CAN_TX_REGS = tuple(CAN_TI0R + 16 * n + 4 * k for n in range(CAN_MAILBOXES) for k in range(4))
CAN_MCR_TXFP = 1 << 2  # transmit in request order, else by identifier
CAN_RI0R, CAN_RDT0R, CAN_RDL0R, CAN_RDH0R = CAN + 0x1B0, CAN + 0x1B4, CAN + 0x1B8, CAN + 0x1BC
TIM2_CNT = 0x40000024
TIM3_CNT = 0x40000424
TIM5_CNT = 0x40000C24
SPI1_SR, SPI1_DR = 0x40013008, 0x4001300C
SPI_SR_RXNE, SPI_SR_TXE, SPI_SR_OVR, SPI_SR_BSY = 1 << 0, 1 << 1, 1 << 6, 1 << 7
RING_LEN = 32  # FJA_CAN_RING_LEN
RX_RING_OFF = 212  # offsetof(fja_bxcan_t, rx) on the target (fja_bxcan.h)
URGENT_LEN = 4  # FJA_BXCAN_URGENT_LEN

READS = (RCC_CR, RCC_CFGR, FLASH_ACR, CAN_MCR, CAN_MSR, CAN_TSR, CAN_RF0R, CAN_RI0R, CAN_RDT0R,
         CAN_RDL0R, CAN_RDH0R, TIM2_CNT, TIM3_CNT, SPI1_DR)
WRITES = (CAN_MCR, CAN_RF0R) + CAN_TX_REGS


def as5047p_frame(angle):
    v = angle & 0x3FFF
    parity = bin(v).count("1") & 1
    return v | (parity << 15)


def biss_crc6(data, n_bits):
    """The BiSS-C CRC of the n_bits low bits of data: the remainder of data
    times x^6 divided by x^6 + x + 1 (0x43), start value 0, inverted
    (long division, written apart from the image's shift register)."""
    r = (data & ((1 << n_bits) - 1)) << 6
    for i in range(n_bits + 5, 5, -1):
        if (r >> i) & 1:
            r ^= 0x43 << (i - 6)
    return ~r & 0x3F


class BissSensor:
    """A BiSS-C single-cycle sensor of `bits` single-turn bits on SL, one bit
    per MA clock (fja_stm32_biss.h): idle high at the first clock, one more
    high for the line's delay, Ack low for LEAD_ACK clocks, Start, CDS 0,
    the position latched at the request's first clock (MSB first), nE and
    nW high, the CRC-6 over position, nE and nW, then the timeout's low.
    A frame ends when MA stays high past the timeout: at the next tick
    (idle()).  crc_error: the CRC's lowest bit sent flipped."""

    LEAD_HIGH, LEAD_ACK = 2, 2

    def __init__(self, bits):
        self.bits = bits
        self.position = 0
        self.crc_error = False
        self.frames = []  # (position, CRC sent) of every frame begun
        self.idle()

    def idle(self):
        self._stream = None

    def clock16(self):
        """The 16 bits SL gives during one 16-bit word of MA clocks, the first the MSB."""
        if self._stream is None:
            p = self.position & ((1 << self.bits) - 1)
            data = (p << 2) | 0b11  # nE, nW high: no error, no warning
            crc = biss_crc6(data, self.bits + 2) ^ (1 if self.crc_error else 0)
            self.frames.append((p, crc))
            bits = "1" * self.LEAD_HIGH + "0" * self.LEAD_ACK + "10"  # Start, CDS
            bits += format(data, "0%db" % (self.bits + 2)) + format(crc, "06b")
            self._stream = [int(c) for c in bits]
        w = 0
        for _ in range(16):
            w = (w << 1) | (self._stream.pop(0) if self._stream else 0)  # timeout: low
        return w


class BissSpi:
    """SPI1 as the BiSS-C master uses it, at the register boundary: a write
    of DR goes into the transmit buffer, which moves into the shift register
    when that is free; a word shifted (16 MA clocks, the sensor's 16 SL bits
    received) goes into the receive buffer, or sets OVR when that is still
    full.  The peripheral takes no time of its own: a word in the shift
    register completes when SR is read while the CPU could be waiting on it
    (RXNE clear, or TXE clear).  A DR read then an SR read clears OVR."""

    def __init__(self, sensor):
        self.sensor = sensor
        self.tx = self.shift = self.rx = None
        self.last = 0
        self.ovr = False
        self.dr_read = False
        self.lost = 0  # writes of DR with TXE clear (a word lost)

    def _complete(self):
        w = self.sensor.clock16()
        if self.rx is not None:
            self.ovr = True
        else:
            self.rx = w
        self.shift, self.tx = self.tx, None

    def write_dr(self, v):
        if self.tx is not None:
            self.lost += 1
        self.tx = v & 0xFFFF
        if self.shift is None:
            self.shift, self.tx = self.tx, None

    def read_sr(self):
        if self.shift is not None and (self.rx is None or self.tx is not None):
            self._complete()
        v = ((SPI_SR_TXE if self.tx is None else 0) | (SPI_SR_RXNE if self.rx is not None else 0) |
             (SPI_SR_OVR if self.ovr else 0) | (SPI_SR_BSY if self.shift is not None else 0))
        if self.dr_read:
            self.ovr = False
        self.dr_read = False
        return v

    def read_dr(self):
        if self.rx is not None:
            self.last, self.rx = self.rx, None
        self.dr_read = True
        return self.last


class StoredJoint:
    """A joint encoder of `bits` bits and the board's stored parameter record
    for it (record: the bytes written into parameter sector 1, sector 2
    erased): 14 the AS5047P (modelled as without a record), any other a
    BiSS-C sensor (BissSensor on BissSpi).  crc_error_from: the tick from
    which the BiSS-C sensor's CRC is broken, None never."""

    def __init__(self, bits, record, crc_error_from=None):
        self.bits = bits
        self.record = record
        self.crc_error_from = crc_error_from
        self.biss = bits != 14


class Peripherals:
    def __init__(self, biss=None, hold_tx=False):
        self.biss = BissSpi(BissSensor(biss)) if biss else None
        self.hold_tx = hold_tx
        self.mcr = 0x00010002  # reset: SLEEP
        self.rx = []           # (id, dlc, data bytes)
        self.motor_cnt = 0
        self.joint_angle = 0
        self.now_us = 0
        self.tx = []           # (id, dlc, first word) of the frames sent
        self.bus = []          # (id, dlc, data bytes) of the frames on the bus, in its order
        self._tx = [{} for _ in range(CAN_MAILBOXES)]  # each mailbox's registers
        self._held = []        # (mailbox, request number, frame) of the full mailboxes
        self._requests = 0
        self.tx_full = []      # (the frames requested so far, held) at each TSR read with none empty

    def bus_idle(self):
        """The frames held in the transmit mailboxes go onto the bus (in the
        order of their requests with MCR.TXFP, else the lowest identifier
        first) and the mailboxes are empty.  Nothing held without hold_tx."""
        key = (lambda h: h[1]) if self.mcr & CAN_MCR_TXFP else (lambda h: (h[2][0], h[1]))
        self.bus += [h[2] for h in sorted(self._held, key=key)]
        self._held = []

    def read(self, addr):
        if addr == RCC_CR:
            return (1 << 17) | (1 << 25) | (1 << 16) | (1 << 24)
        if addr == RCC_CFGR:
            return 0x940A
        if addr == FLASH_ACR:
            return 0x705
        if addr == CAN_MCR:
            return self.mcr
        if addr == CAN_MSR:
            return (self.mcr & 1) | (self.mcr & 2)
        if addr == CAN_TSR:
            # TME2..0 (bits 28..26) of the empty mailboxes, CODE (25..24) the lowest
            free = [n for n in range(CAN_MAILBOXES) if n not in {h[0] for h in self._held}]
            if not free:
                self.tx_full.append((self._requests, [h[2][0] for h in self._held]))
            return sum(1 << (26 + n) for n in free) | ((free[0] if free else 0) << 24)
        if addr == CAN_RF0R:
            return min(len(self.rx), 3)
        if addr in (CAN_RI0R, CAN_RDT0R, CAN_RDL0R, CAN_RDH0R):
            if not self.rx:
                return 0
            fid, dlc, data = self.rx[0]
            d = bytes(data) + bytes(8 - len(data))
            # RIR: a 29-bit identifier in bits 31..3 with IDE (bit 2), else 11 bits in 31..21
            rir = (fid << 3) | 4 if fid > 0x7FF else fid << 21
            return {CAN_RI0R: rir, CAN_RDT0R: dlc,
                    CAN_RDL0R: struct.unpack("<I", d[:4])[0],
                    CAN_RDH0R: struct.unpack("<I", d[4:])[0]}[addr]
        if addr == TIM2_CNT:
            return self.now_us & 0xFFFFFFFF
        if addr == TIM3_CNT:
            return self.motor_cnt & 0xFFFF
        if addr == SPI1_DR:
            if self.biss:
                return self.biss.read_dr()
            return as5047p_frame(self.joint_angle)
        if addr == SPI1_SR and self.biss:
            return self.biss.read_sr()
        raise KeyError(addr)

    def write(self, addr, v):
        if addr == CAN_MCR:
            self.mcr = v
        elif addr == CAN_RF0R and (v & (1 << 5)) and self.rx:
            self.rx.pop(0)
        elif addr in CAN_TX_REGS:
            mb, off = divmod(addr - CAN_TI0R, 16)
            reg = off // 4  # TIR, TDTR, TDLR, TDHR
            m = self._tx[mb]
            if reg == 0:  # TIR
                # IDE (bit 2): a 29-bit identifier in bits 31..3, else 11 bits in 31..21
                m["id"] = (v >> 3) & 0x1FFFFFFF if v & 4 else (v >> 21) & 0x7FF
                if v & 1:  # TXRQ: the frame is sent
                    dlc = m.get("dlc", 0)
                    self.tx.append((m["id"], dlc, m.get("lo", 0)))
                    f = (m["id"], dlc, struct.pack("<II", m.get("lo", 0), m.get("hi", 0))[:dlc])
                    if self.hold_tx:
                        self._held.append((mb, self._requests, f))
                        self._requests += 1
                    else:
                        self.bus.append(f)
            else:
                m[("dlc", "lo", "hi")[reg - 1]] = v & 0xF if reg == 1 else v
        elif addr == SPI1_DR and self.biss:
            self.biss.write_dr(v)


_REG = {"r%d" % i: i for i in range(13)}
_REG.update({"sl": 10, "fp": 11, "ip": 12, "sp": 13, "lr": 14, "pc": 15})


def instructions(tools, image):
    """{address: (mnemonic, operands)} of the image's code."""
    dis = subprocess.run([tools + "objdump", "-d", "--no-show-raw-insn", image],
                         capture_output=True, text=True, check=True).stdout
    out = {}
    for line in dis.splitlines():
        m = re.match(r"^ +([0-9a-f]+):\t(\S+)\t?([^@;]*)", line)
        if m:
            out[int(m.group(1), 16)] = (m.group(2), m.group(3).strip())
    return out


def symbol(tools, image, name):
    syms = subprocess.run([tools + "nm", image], capture_output=True, text=True,
                          check=True).stdout
    for line in syms.splitlines():
        f = line.split()
        if len(f) == 3 and re.fullmatch(re.escape(name) + r"(\.lto_priv\.\d+)?", f[2]):
            return int(f[0], 16)
    raise SystemExit("board_run: no symbol %s in %s" % (name, image))


def symbol_size(tools, image, name):
    syms = subprocess.run([tools + "nm", "-S", image], capture_output=True, text=True,
                          check=True).stdout
    for line in syms.splitlines():
        f = line.split()
        if len(f) == 4 and re.fullmatch(re.escape(name) + r"(\.lto_priv\.\d+)?", f[3]):
            return int(f[1], 16)
    raise SystemExit("board_run: no symbol %s in %s" % (name, image))


def function_range(tools, image, name):
    syms = subprocess.run([tools + "nm", "-S", image], capture_output=True, text=True,
                          check=True).stdout
    for line in syms.splitlines():
        f = line.split()
        if len(f) == 4 and f[3] == name:
            return int(f[0], 16), int(f[0], 16) + int(f[1], 16)
    raise SystemExit("board_run: no function %s in %s" % (name, image))


def _uleb(d, i):
    r = sh = 0
    while True:
        b = d[i]
        i += 1
        r |= (b & 0x7F) << sh
        sh += 7
        if b < 0x80:
            return r, i


def _section(tools, image, name):
    out = subprocess.run([tools + "readelf", "-S", "-W", image], capture_output=True, text=True,
                         check=True).stdout
    for line in out.splitlines():
        f = line.replace("[ ", "[").split()
        if len(f) > 5 and f[1] == name:
            off, size = int(f[4], 16), int(f[5], 16)
            with open(image, "rb") as fh:
                fh.seek(off)
                return fh.read(size)
    raise SystemExit("board_run: no section %s in %s" % (name, image))


def _rnglist(d, off):
    """A DWARF 5 range list (.debug_rnglists at off): [(begin, end)]."""
    out, base, i = [], 0, off
    while True:
        k = d[i]
        i += 1
        if k == 0:  # DW_RLE_end_of_list
            return out
        if k == 5:  # DW_RLE_base_address
            base = struct.unpack_from("<I", d, i)[0]
            i += 4
        elif k == 4:  # DW_RLE_offset_pair
            a, i = _uleb(d, i)
            b, i = _uleb(d, i)
            out.append((base + a, base + b))
        elif k == 6:  # DW_RLE_start_end
            a, b = struct.unpack_from("<II", d, i)
            i += 8
            out.append((a, b))
        elif k == 7:  # DW_RLE_start_length
            a = struct.unpack_from("<I", d, i)[0]
            i += 4
            n, i = _uleb(d, i)
            out.append((a, a + n))
        else:
            raise SystemExit("board_run: range list entry kind %d not handled" % k)


@functools.lru_cache(maxsize=None)
def member_offsets(tools, image, typedef):
    """{member: byte offset} of the structure the typedef names, and its size,
    from the image's debug information (the target's own layout)."""
    info = subprocess.run([tools + "readelf", "--debug-dump=info", image],
                          capture_output=True, text=True, check=True).stdout
    dies, cur = {}, None
    order = []
    for line in info.splitlines():
        m = re.match(r"^ <(\d+)><([0-9a-f]+)>: Abbrev Number: \d+ \((\w+)\)", line)
        if m:
            cur = {"depth": int(m.group(1)), "tag": m.group(3)}
            dies[int(m.group(2), 16)] = cur
            order.append(int(m.group(2), 16))
            continue
        m = re.match(r"^\s+<[0-9a-f]+>\s+(DW_AT_\w+)\s*:\s*(.*)$", line)
        if m and cur is not None:
            cur[m.group(1)] = m.group(2).strip()
    for off in order:
        d = dies[off]
        if d["tag"] != "DW_TAG_typedef" or d.get("DW_AT_name", "").split(": ")[-1] != typedef:
            continue
        t = re.match(r"<0x([0-9a-f]+)>", d.get("DW_AT_type", ""))
        st = int(t.group(1), 16) if t else None
        if st not in dies or dies[st]["tag"] != "DW_TAG_structure_type":
            continue
        out = {}
        for o in order[order.index(st) + 1:]:
            m = dies[o]
            if m["depth"] <= dies[st]["depth"]:
                break
            if m["depth"] == dies[st]["depth"] + 1 and m["tag"] == "DW_TAG_member" and \
                    "DW_AT_name" in m:
                out[m["DW_AT_name"].split(": ")[-1]] = int(m["DW_AT_data_member_location"], 0)
        return out, int(dies[st]["DW_AT_byte_size"], 0)
    raise SystemExit("board_run: no structure %s in the debug information of %s" % (typedef, image))


def code_ranges(tools, image, name):
    """The addresses of the machine code of function name in the linked image:
    its out-of-line copy and every place it is inlined (the debug information's
    DW_TAG_inlined_subroutine entries and their ranges): [(begin, end)]."""
    info = subprocess.run([tools + "readelf", "--debug-dump=info", image],
                          capture_output=True, text=True, check=True).stdout
    dies, cur = [], None
    for line in info.splitlines():
        m = re.match(r"^ <\d+><([0-9a-f]+)>: Abbrev Number: \d+ \((\w+)\)", line)
        if m:
            cur = {"off": int(m.group(1), 16), "tag": m.group(2)}
            dies.append(cur)
            continue
        m = re.match(r"^\s+<[0-9a-f]+>\s+(DW_AT_\w+)\s*:\s*(.*)$", line)
        if m and cur is not None:
            cur[m.group(1)] = m.group(2).strip()
    named = {d["off"] for d in dies if d["tag"] == "DW_TAG_subprogram" and
             d.get("DW_AT_name", "").split(": ")[-1] == name}
    rng = _section(tools, image, ".debug_rnglists")
    out = []
    for d in dies:
        if d["tag"] not in ("DW_TAG_inlined_subroutine", "DW_TAG_subprogram"):
            continue
        m = re.match(r"<0x([0-9a-f]+)>", d.get("DW_AT_abstract_origin", ""))
        if not m or int(m.group(1), 16) not in named:
            continue
        if "DW_AT_ranges" in d:
            out += _rnglist(rng, int(d["DW_AT_ranges"].split()[0], 16))
        elif "DW_AT_low_pc" in d:
            lo = int(d["DW_AT_low_pc"], 16)
            hi = d["DW_AT_high_pc"]
            out.append((lo, lo + int(hi, 0) if not hi.startswith("0x8") else int(hi, 16)))
    try:
        out.append(function_range(tools, image, name))
    except SystemExit:
        pass
    if not out:
        raise SystemExit("board_run: no machine code of %s in %s" % (name, image))
    return sorted(out)


class Board:
    """The board image on QEMU under the gdbstub, stopped at the entry of its first tick."""

    def __init__(self, qemu, tools, image, joint=None, hold_tx=False):
        """joint: None, the AS5047P on the image's defaults (empty parameter
        sectors); or a BissJoint, its sensor modelled and its record stored.
        hold_tx: the transmit mailboxes hold their frames until
        Peripherals.bus_idle (else a frame leaves at once)."""
        self.insn = instructions(tools, image)
        a = sorted(self.insn)
        self.next_insn = dict(zip(a, a[1:] + [a[-1] + 4]))
        self.entry = function_range(tools, image, "TIM4_IRQHandler")[0]
        self.board = symbol(tools, image, "board")
        # fja_board_t ends with ticks, last_cycles, max_cycles (fja_board.h)
        self.board_off = symbol_size(tools, image, "board") - 12
        # fja_bxcan_t: cfg (204 B, with its 14 acceptance filters of 12 B and
        # the urgent hook), timing (6 B), then the receive ring at RX_RING_OFF
        # (212): FJA_CAN_RING_LEN frames of 16 B, head, tail, overruns
        # (fja_can_ring.h); then the urgent lane (URGENT_LEN entries of a
        # frame and a ring mark, 20 B), its head and tail, three counters and
        # started (24 B).  The size of the object checks the layout.  Frames
        # go into the ring, where the receive interrupt puts every frame that
        # is not a stop (the scenarios send no stop).
        self.can = symbol(tools, image, "can")
        if symbol_size(tools, image, "can") != (RX_RING_OFF + RING_LEN * 16 + 12 +
                                                URGENT_LEN * 20 + 24):
            raise SystemExit("board_run: fja_bxcan_t is not the layout this runner knows")
        self.park = symbol(tools, image, "fja_board_park")
        biss = joint is not None and joint.biss
        self.dev = Peripherals(joint.bits if biss else None, hold_tx)
        self.started = False
        s = socket.socket()
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
        s.close()
        self.cmdline = [qemu, "-M", "netduinoplus2", "-display", "none", "-monitor", "none",
                        "-icount", "shift=0,align=off,sleep=off", "-serial", "null",
                        "-gdb", "tcp:127.0.0.1:%d" % port, "-S", "-kernel", image]
        self.q = subprocess.Popen(self.cmdline, stdout=subprocess.DEVNULL,
                                  stderr=subprocess.DEVNULL)
        try:
            self.r = Remote(port)
            for a in READS + ((SPI1_SR,) if biss else ()):
                self.r.insert(3, a, 4)
            for a in WRITES + ((SPI1_DR,) if biss else ()):
                self.r.insert(2, a, 4)
            if joint:
                self.store_record(tools, image, joint.record)
            self.r.insert(0, self.entry)
            self.r.insert(0, self.park)
            self.run_to_tick()
        except BaseException:
            self.close()
            raise

    def store_record(self, tools, image, record):
        """The parameter sectors as a board that stored record has them: the
        record at the start of sector 1 (page A), the rest of both sectors
        erased (0xFF).  QEMU's gdbstub writes its flash (a ROM to the core)."""
        start = symbol(tools, image, "_fja_params_start")
        end = symbol(tools, image, "_fja_params_end")
        data = bytes(record) + b"\xff" * (end - start - len(record))
        for off in range(0, len(data), 1024):
            self.r.write(start + off, data[off:off + 1024])
        if self.r.read(start, len(record)) != bytes(record):
            raise SystemExit("board_run: the parameter record did not go into the emulated flash")

    def close(self):
        try:
            self.r.close()
        except AttributeError:
            pass
        if self.q.poll() is None:
            self.q.kill()
        self.q.wait()

    def _access(self, stop):
        m = re.search(r"(r?watch|awatch):([0-9a-f]+);", stop)
        addr = int(m.group(2), 16)
        pc = self.r.pc()
        op, args = self.insn[pc]
        regs = re.findall(r"\b(r\d+|sl|fp|ip|lr)\b", args)
        kind = 3 if m.group(1) == "rwatch" else 2
        if kind == 3 and not op.startswith("ldr") or kind == 2 and not op.startswith("str"):
            raise SystemExit("board_run: 0x%x: %s %s at a watched register 0x%x" %
                             (pc, op, args, addr))
        if kind == 2:
            self.dev.write(addr, self.r.reg(_REG[regs[0]]))
        self.r.remove(kind, addr, 4)
        self.r.step()
        self.r.insert(kind, addr, 4)
        if kind == 3:
            v = self.dev.read(addr)
            if op.startswith("ldrh"):
                v &= 0xFFFF
            elif op.startswith("ldrb"):
                v &= 0xFF
            self.r.set_reg(_REG[regs[0]], v)

    def run_to_tick(self):
        """Run until the next entry of the tick interrupt (TIM4 at 1 kHz)."""
        if self.started:
            # off the breakpoint first: QEMU would stop on it again at once
            self.r.remove(0, self.entry)
            stop = self.r.step()
            self.r.insert(0, self.entry)
            if "watch" in stop:
                self._access(stop)
        self.started = True
        self.run_to(self.entry)

    def run_to(self, target):
        """Continue, serving the modelled registers, until the core stops at
        the breakpoint at target (one the caller inserted); fail on any other
        stop, the image parking among them."""
        while True:
            stop = self.r.cont()
            if "watch" in stop:
                self._access(stop)
                continue
            pc = self.r.pc()
            if pc == target:
                return
            if pc == self.park:
                raise SystemExit("board_run: the image parked (fja_board_park, reason %d, "
                                 "code %d)" % (self.r.reg(0), self.r.reg(1)))
            raise SystemExit("board_run: unexpected stop %r at 0x%x" % (stop, pc))

    def core_store(self, addr, value, byte=False):
        """Have the core store value at addr (a word, or with byte its low
        byte) by one of the image's own store instructions: QEMU's gdbstub
        writes RAM but not device registers (the NVIC among them), the core
        does.  The instruction's two registers and the pc are set, the one
        instruction stepped, and the three put back."""
        op = "strb" if byte else "str"
        for site in sorted(self.insn):
            m = re.match(r"(r[0-7]), \[(r[0-7])(?:, #0)?\]$", self.insn[site][1])
            if self.insn[site][0] == op and m and m.group(1) != m.group(2):
                break
        else:
            raise SystemExit("board_run: no `%s rA, [rB]` in the image" % op)
        ra, rb = _REG[m.group(1)], _REG[m.group(2)]
        saved = {n: self.r.reg(n) for n in (ra, rb, 15)}
        self.r.set_reg(ra, value)
        self.r.set_reg(rb, addr)
        self.r.set_reg(15, site)
        self.r.step()
        after = self.r.pc()
        for n, v in saved.items():
            self.r.set_reg(n, v)
        if after != self.next_insn[site]:
            raise SystemExit("board_run: the store at 0x%x went on to 0x%x, not the next "
                             "instruction" % (site, after))

    def own_count(self):
        """(board.ticks, board.last_cycles): the image's own tick counter and its
        count of the last tick (TIM5 read at the handler's entry to the end of
        fja_board_tick)."""
        return struct.unpack("<II", self.r.read(self.board + self.board_off, 8))

    def step_interrupt(self, on_tick, attribute):
        """Single-step the tick interrupt from its entry (where the core is
        stopped) until the core is back in thread mode.  QEMU's clock runs on
        while the core stops at a breakpoint, so a second tick may be pending
        when the first returns and follow it at once (tail-chained): each
        entry of the handler starts a tick, on_tick() is called there to give
        it its inputs.  Returns one dict per tick: "tick", the instructions
        retired from the handler's entry to the next entry or the return to
        thread mode, and for each attribute[name] (a predicate of an address)
        those at such an address, a call from such an address counting with
        everything it runs until it returns; "own", the image's own count of
        that tick (board.last_cycles); "stack", the bytes of the main stack the
        interrupt used, its exception frame included; "trace", the (address, next address) of
        every instruction retired."""
        self.r.remove(0, self.entry)
        ticks = []
        frames = [frozenset()]  # the names each active call counts for
        returns = [None]
        pc = self.r.pc()
        while True:
            if pc == self.entry:
                if ticks:
                    ticks[-1]["own"] = self.own_count()[1]
                on_tick()
                ticks.append(dict.fromkeys(["tick"] + list(attribute), 0))
                ticks[-1]["trace"] = []
                regs = self.r.regs()
                sp, lr = regs[13], regs[14]
                # the exception frame below sp_top: 26 words with the FP
                # context (EXC_RETURN bit 4 clear), else 8; 4 B more when the
                # core aligned the frame (bit 9 of the stacked xPSR)
                frame = 104 if lr & 0x10 == 0 else 32
                if self.r.read32(sp + 28) & (1 << 9):
                    frame += 4
                sp_top, sp_min = sp + frame, sp
            stop, npc, xpsr, sp = self.r.step_pc_xpsr_sp()
            if "watch" in stop:
                self._access(stop)
                npc, xpsr, sp = self.r.pc_xpsr_sp()
            sp_min = min(sp_min, sp)
            ticks[-1]["stack"] = sp_top - sp_min
            tags = frames[-1] | {n for n, f in attribute.items() if f(pc)}
            ticks[-1]["tick"] += 1
            ticks[-1]["trace"].append((pc, npc))
            for n in tags:
                ticks[-1][n] += 1
            if self.insn[pc][0] in ("bl", "blx"):
                frames.append(frozenset(tags))
                returns.append(self.next_insn[pc])
            while returns[-1] is not None and npc == returns[-1]:
                frames.pop()
                returns.pop()
            pc = npc
            if xpsr & 0x1FF == 0:  # thread mode: the interrupt returned
                break
        ticks[-1]["own"] = self.own_count()[1]
        self.r.insert(0, self.entry)
        self.started = False  # already off the breakpoint
        return ticks

    def read_members(self, tools, image, addr, typedef, fields):
        """Members of the structure the typedef names at addr, from the image's
        debug information: fields {member: struct format of it}."""
        off, _ = member_offsets(tools, image, typedef)
        return {n: struct.unpack("<" + f, self.r.read(addr + off[n], struct.calcsize(f)))[0]
                for n, f in fields.items()}

    def boot_status(self, tools, image):
        """The fja_params_boot_t the image booted with (app.params.boot_status)."""
        app, _ = member_offsets(tools, image, "fja_app_t")
        link, _ = member_offsets(tools, image, "fja_app_params_link_t")
        return struct.unpack("<i", self.r.read(symbol(tools, image, "app") + app["params"] +
                                               link["boot_status"], 4))[0]

    def biss_state(self, tools, image):
        """The image's own record of its BiSS-C reads (fja_stm32_sense_t of the
        board's sensing part, `sense`): {"counts": verdicts by
        fja_biss_status_t, "pos": the last decoded position, "errors": joint
        readings not valid}."""
        off, size = member_offsets(tools, image, "fja_stm32_sense_t")
        if symbol_size(tools, image, "sense") != size:
            raise SystemExit("board_run: `sense` is not an fja_stm32_sense_t")
        base = symbol(tools, image, "sense")
        counts = struct.unpack("<7I", self.r.read(base + off["biss_counts"], 28))
        return {"counts": counts, "pos": self.r.read32(base + off["biss_pos"]),
                "errors": self.r.read32(base + off["spi_errors"])}

    def receive(self, frames):
        """Frames into the CAN part's receive ring, as its interrupt would push
        every frame that is not a stop (the urgent lane's): an identifier
        above 0x7FF as a 29-bit frame, else an 11-bit one."""
        ring = self.can + RX_RING_OFF
        head, tail = struct.unpack("<II", self.r.read(ring + RING_LEN * 16, 8))
        for fid, dlc, data in frames:
            if head - tail >= RING_LEN:
                raise SystemExit("board_run: the receive ring is full")
            d = bytes(data) + bytes(8 - len(data))
            self.r.write(ring + 16 * (head % RING_LEN),  # fja_hal_can_frame_t
                         struct.pack("<IBBB8sx", fid, int(fid > 0x7FF), 0, dlc, d))
            head += 1
        self.r.write32(ring + RING_LEN * 16, head)


# ---- scenarios -------------------------------------------------------------

NODE = 1  # fja_board_params: the board's node id
MOTOR_CPR, JOINT_CPR = 409600.0, 16384.0  # fja_app_cfg_default
# fja_biss_status_t, in its order
BISS_VERDICTS = ("OK", "WARNING", "ERROR", "CRC", "STALE", "NO_ACK", "NO_START")
STIFFNESS_NM_RAD = 200.0                  # fja_defaults.c
FN = {"SET_MODE": 0x01, "SET_TORQUE": 0x02, "CLEAR_FAULT": 0x04, "SET_STRUCTURE": 0x05,
      "STOP_IDENT": 0x08, "HEARTBEAT": 0x0C, "ERROR": 0x10, "STATUS": 0x11, "FAULT": 0x0E}
SCENARIOS = ("zero_torque", "torque", "burst", "quiet")


CMD_PREFIX = 0x16000800  # FJA_CAN_CMD_PREFIX: every command-protocol frame is 29-bit


def frame(fn, data=b"", node=NODE, dlc=None):
    return (CMD_PREFIX | (FN[fn] << 6) | node, len(data) if dlc is None else dlc, data)


def function_of(fid):
    """The function code of a command-protocol identifier, None for any other."""
    return (fid >> 6) & 0x1F if fid & ~0x7FF == CMD_PREFIX else None


SETUP_TICKS = 2  # scenario_inputs: the clear, then the mode


def scenario_inputs(name, t, joint_cpr=16384, motor_cpr=MOTOR_CPR):
    """The encoder readings (motor count, joint angle) and the frames received
    before tick t of scenario name (the board image's own configuration:
    STATUS every 10th tick, node 1):
      zero_torque  zero-torque mode, joint swinging 0.5 rad at 1 Hz, one
                   SET_TORQUE 0 per tick
      torque       torque mode, grounded joint, 1 N m at 5 Hz, one SET_TORQUE
                   per tick
      burst        zero-torque, four frames per tick (the most a tick takes from
                   a 1 Mbit/s bus): one command, one for another node, one
                   malformed (answered by an ERROR frame), one STOP_IDENT
      quiet        zero-torque as zero_torque, but no frame at all after the
                   set-up (within the command timeout of 100 ticks): the
                   tick's cost without the frame path
    Tick 0 clears the fault the image latches when it boots on its defaults
    (empty parameter sectors; none with a stored record) and sets the
    structure; tick 1 sets the mode (a clear acts after the next tick's
    checks, and a SET_MODE in the tick of the clear is refused: fja_app.h).
    joint_cpr: the joint encoder's counts per revolution (2^14 the AS5047P,
    2^bits a BiSS-C one); motor_cpr: the motor encoder's counts per output
    revolution."""
    f_hz = 5.0 if name == "torque" else 1.0
    x = math.sin(2.0 * math.pi * f_hz * t / 1000.0)
    if t == 0:
        return 0, 0, [frame("CLEAR_FAULT"), frame("SET_STRUCTURE", b"\0")]
    if t == 1:
        mode = 2 if name == "torque" else 1
        return 0, 0, [frame("SET_MODE", bytes([mode]))]
    if name == "torque":
        joint_rad, motor_rad = 0.0, x / STIFFNESS_NM_RAD
        frames = [frame("SET_TORQUE", struct.pack("<f", x))]
    else:
        joint_rad = motor_rad = 0.5 * x
        frames = [frame("SET_TORQUE", struct.pack("<f", 0.0))]
    if name == "quiet":
        frames = []
    if name == "burst":
        frames += [frame("SET_TORQUE", struct.pack("<f", 0.0), node=NODE + 1),
                   frame("SET_TORQUE", b"\0\0\0", dlc=3), frame("STOP_IDENT")]
    motor = int(round(motor_rad * motor_cpr / (2.0 * math.pi)))
    joint = (int(round(joint_rad * joint_cpr / (2.0 * math.pi))) + joint_noise(t)) % joint_cpr
    return motor, joint, frames


def joint_noise(t):
    """The joint encoder's reading noise, deterministic: -2..2 counts (1.4
    counts rms; the AS5047P's, and at 19 bits about an AksIM-2 class part's)
    from a multiplicative hash of the tick.  A real part's reading moves
    by a count or more on every sample, and the board image's stuck-value
    check (JOINT_STUCK, docs/safety.md) trips on one that stands."""
    return ((t * 2654435761) >> 16) % 5 - 2


def nvic_priorities(qemu, tools, image, irqs):
    """Boot the image to the entry of its first tick and read the priority
    of each interrupt number in irqs off its NVIC (IPR, 4 bits implemented,
    the byte's upper half): {irq: priority}."""
    b = Board(qemu, tools, image)
    try:
        return {irq: b.r.read(NVIC_IPR + irq, 1)[0] >> 4 for irq in irqs}
    finally:
        b.close()


def stop_during_tick(qemu, tools, image, can_above_tick=False, at_tick=12):
    """A stop for the node that arrives while a tick runs, on the image.
    Boots it and runs the zero_torque scenario's set-up and ticks up to
    at_tick, every tick single-stepped (as the cost report runs them, so
    that the image's own deadline sees each tick's instructions only); at
    the entry of tick at_tick puts SET_MODE DISABLED for node 1 into the
    modelled receive FIFO and pends CAN1_RX0, as bxCAN does when a frame
    arrives, and runs on (at full speed: QEMU takes no interrupt while it
    single-steps) to the receive interrupt's entry: its stack pointer there
    against the tick's at its entry, and the image's own tick count
    (board.ticks).  The next tick gets no frame.  The controller's
    mode (app.ctrl.mode) is read at the entry of ticks at_tick, at_tick + 1
    and at_tick + 2.  can_above_tick: CAN1_RX0 and CAN1_SCE set above the
    tick first (priorities 0 and 1, as the board once had them).  Returns
    {"nested": the receive interrupt preempted the tick, "sp_tick",
    "sp_rx", "ticks_at_entry", "ticks_at_rx", "modes", "fifo": frames the
    FIFO still held at the next tick's entry}."""
    b = Board(qemu, tools, image)
    try:
        app_off, _ = member_offsets(tools, image, "fja_app_t")
        ctrl_off, _ = member_offsets(tools, image, "fja_ctrl_t")
        mode_at = symbol(tools, image, "app") + app_off["ctrl"] + ctrl_off["mode"]
        rx_entry = function_range(tools, image, "CAN1_RX0_IRQHandler")[0]

        def mode():
            return struct.unpack("<i", b.r.read(mode_at, 4))[0]

        t = [0]

        def on_tick(frames=True):
            motor, angle, fr = scenario_inputs("zero_torque", t[0])
            b.dev.motor_cnt, b.dev.joint_angle = motor, angle
            b.dev.now_us = 1000 * (t[0] + 1)
            if frames:
                b.receive(fr)
            t[0] += 1

        if can_above_tick:
            b.core_store(NVIC_IPR + IRQ_CAN1_RX0, 0 << 4, byte=True)
            b.core_store(NVIC_IPR + IRQ_CAN1_SCE, 1 << 4, byte=True)
        while t[0] < at_tick:
            b.step_interrupt(on_tick, {})
            b.run_to_tick()
        if t[0] != at_tick:
            raise SystemExit("board_run: tick %d followed the one before it at once; "
                             "run again" % at_tick)
        out = {"modes": [mode()]}
        on_tick()
        out["sp_tick"] = b.r.regs()[13]
        out["ticks_at_entry"] = b.own_count()[0]
        b.dev.rx.append(frame("SET_MODE", bytes([0])))
        b.core_store(NVIC_ISPR0, 1 << IRQ_CAN1_RX0)
        # on from the tick's entry to the receive interrupt's, at full speed:
        # QEMU takes no interrupt while it single-steps
        b.r.remove(0, b.entry)
        b.r.insert(0, rx_entry)
        b.run_to(rx_entry)
        out["sp_rx"] = b.r.regs()[13]
        out["ticks_at_rx"] = b.own_count()[0]
        out["nested"] = out["ticks_at_rx"] == out["ticks_at_entry"] or \
            out["sp_rx"] != out["sp_tick"]
        if out["nested"]:
            return out  # the rest would run on the preempted tick's frame
        b.r.remove(0, rx_entry)
        b.r.insert(0, b.entry)
        b.started = False
        b.run_to_tick()  # the receive interrupt, on to the next tick's entry
        out["fifo"] = len(b.dev.rx)
        out["modes"].append(mode())
        b.step_interrupt(lambda: on_tick(frames=False), {})
        b.run_to_tick()
        out["modes"].append(mode())
        return out
    finally:
        b.close()


def run_scenario(qemu, tools, image, name, n_ticks, attribute, joint=None):
    """Boot the image, run n_ticks + SETUP_TICKS ticks of the scenario (ticks 0
    and 1 set it up), every one single-stepped.  joint: None (the AS5047P)
    or a BissJoint.  Returns (per-tick counts of ticks 2.., frames sent,
    with a BiSS-C joint the image's record of its reads (Board.biss_state)
    and the positions the sensor sent, else None and [])."""
    b = Board(qemu, tools, image, joint)
    try:
        t = [0]

        def on_tick():
            cpr = 1 << joint.bits if joint else 16384
            motor, angle, frames = scenario_inputs(name, t[0], cpr)
            b.dev.motor_cnt, b.dev.joint_angle = motor, angle
            if b.dev.biss:
                sensor = b.dev.biss.sensor
                sensor.idle()  # MA high since the last request: the timeout is over
                sensor.position = angle
                sensor.crc_error = joint.crc_error_from is not None and t[0] >= joint.crc_error_from
            b.dev.now_us = 1000 * (t[0] + 1)
            b.receive(frames)
            t[0] += 1

        counts = []
        while t[0] < n_ticks + SETUP_TICKS:
            counts += b.step_interrupt(on_tick, attribute)
            if t[0] < n_ticks + SETUP_TICKS:
                b.run_to_tick()
        if joint is None:
            return counts[SETUP_TICKS:], list(b.dev.tx), None, []
        state = {"boot": b.boot_status(tools, image)}
        if not b.dev.biss:
            return counts[SETUP_TICKS:], list(b.dev.tx), state, []
        if b.dev.biss.lost:
            raise SystemExit("board_run: %d SPI words written with TXE clear" % b.dev.biss.lost)
        state.update(b.biss_state(tools, image))
        return counts[SETUP_TICKS:], list(b.dev.tx), state, list(b.dev.biss.sensor.frames)
    finally:
        b.close()
