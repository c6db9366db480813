# SPDX-License-Identifier: Apache-2.0
"""cycle_model.py - cycles of an instruction trace on an STM32F405 at 168 MHz, 5 wait states.

A model, not a measurement (QEMU has no cycle model).  Per instruction, the
Cortex-M4 Technical Reference Manual's counts (r0p1, chapter 3, and the
FPv4-SP unit's instruction timings):
  data processing, MOV, compare, IT, MUL            1
  LDR/STR and their byte, halfword, exclusive forms  2
  LDRD/STRD                                          3
  LDM/STM/PUSH/POP of N registers                    1 + N
  VLDR/VSTR                                          2
  VLDM/VSTM/VPUSH/VPOP of N words                    1 + N
  VMOV, VADD/VSUB/VMUL/VNEG/VABS/VCMP/VCVT           1
  VMLA/VMLS/VFMA/VFMS/VNMUL...                       3
  VDIV, VSQRT                                        14
  SDIV/UDIV                                          12 (their worst case)
  MLA/MLS, SMULL/UMULL/SMLAL/UMLAL                   2
  a taken branch (B, BL, BX, BLX, CBZ, a write to PC) + 2 (pipeline refill)
    POP or LDR into PC                               + 3
Flash: the ART accelerator's instruction cache is modelled as 64 lines of
16 B with LRU replacement, its data cache as 8 such lines (literal loads,
[pc, #n]); a fetch after a taken branch whose line is not cached costs the
5 wait states, as does a literal load that misses.  Sequential fetches are
taken as hidden by the prefetch buffer (a 16 B line holds 4 to 8 Thumb
instructions, which take at least as long as the 6-cycle line read).  Not
modelled: the extra cycles of peripheral (APB) accesses, bus contention with
a DMA (the firmware uses none), and interrupt entry and exit (12 cycles
each, added per tick by the caller).
"""
import re
from collections import OrderedDict

WAIT_STATES = 5
LINE = 16
ICACHE_LINES, DCACHE_LINES = 64, 8
EXCEPTION_ENTRY_EXIT = 12 + 12


class Lru:
    def __init__(self, n):
        self.n, self.d = n, OrderedDict()

    def hit(self, line):
        if line in self.d:
            self.d.move_to_end(line)
            return True
        self.d[line] = True
        if len(self.d) > self.n:
            self.d.popitem(last=False)
        return False


def _nregs(args):
    m = re.search(r"\{([^}]*)\}", args)
    if not m:
        return 1
    n = 0
    for part in m.group(1).split(","):
        r = re.match(r"\s*[a-z]+(\d+)-[a-z]+(\d+)", part)
        n += int(r.group(2)) - int(r.group(1)) + 1 if r else 1
    return n


def base_cycles(op, args):
    o = op.split(".")[0]
    if o in ("vdiv", "vsqrt"):
        return 14
    if o in ("sdiv", "udiv"):
        return 12
    if re.match(r"v(n?ml[as]|fm[as]|fnm[as]|nmul)", o):
        return 3
    if o in ("vldr", "vstr"):
        return 2
    if o in ("vldmia", "vldmdb", "vstmia", "vstmdb", "vpush", "vpop", "vldm", "vstm"):
        words = _nregs(args) * (2 if re.search(r"\{d", args) else 1)
        return 1 + words
    if o.startswith("v"):
        return 1
    if o in ("ldrd", "strd"):
        return 3
    if re.match(r"(ldm|stm|push|pop)", o):
        return 1 + _nregs(args)
    if re.match(r"(ldr|str)", o):
        return 2
    if o in ("mla", "mls", "smull", "umull", "smlal", "umlal"):
        return 2
    return 1


class Model:
    """Cycles of traces run one after the other (the caches carry over)."""

    def __init__(self, insn):
        self.insn = insn
        self.icache, self.dcache = Lru(ICACHE_LINES), Lru(DCACHE_LINES)

    def cycles(self, trace, size_of):
        total = EXCEPTION_ENTRY_EXIT
        prev_taken = True
        for pc, npc in trace:
            op, args = self.insn[pc]
            c = base_cycles(op, args)
            line = pc // LINE
            if prev_taken:
                if not self.icache.hit(line):
                    c += WAIT_STATES
            else:
                self.icache.hit(line)
            m = re.search(r"\[pc, #(-?\d+)\]", args)
            if m and re.match(r"v?ldr", op):
                addr = ((pc + 4) & ~3) + int(m.group(1))
                if not self.dcache.hit(addr // LINE):
                    c += WAIT_STATES
            taken = npc != pc + size_of(pc)
            if taken:
                c += 3 if re.match(r"(pop|ldr)", op) else 2
            prev_taken = taken
            total += c
        return total
