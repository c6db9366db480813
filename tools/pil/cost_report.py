#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""cost_report.py - the board image's cost, measured on the flashed image itself (a report).

    cost_report.py --qemu qemu-system-arm --tools arm-none-eabi- \
        --board-image fja_stm32f405.elf [--ticks 50] [--profile N] [--profile-inline N]
    cost_report.py ... --board-image fja_stm32f405.elf --joint biss19 \
        [--record-tool build/host/tools/pil/fja_pil_record] [--scenarios a,b] [--biss-crc-error] \
        [--profile-inline N]
    cost_report.py ... --cia402-image fja_stm32f405_cia402.elf [--ticks 30] [--scenarios a,b] \
        [--drive-identity-error] [--profile-inline N]

Prints, each with its target beside it (docs/compute.md):
  * instructions per tick (min/mean/max) of the tick interrupt, of the
    application step (fja_app_step) and of the controller step
    (fja_ctrl_step), per scenario: the board image runs unmodified on QEMU's
    netduinoplus2 under the gdbstub (board_run.py models the peripherals QEMU
    lacks), every tick single-stepped from the handler's entry to its return.
    Link-time optimisation inlines both steps into the handler, so each is
    the machine code the debug information gives for it (its inlined
    ranges), with everything called from there.  The image's own count of
    each tick (board.last_cycles, TIM5, which QEMU's -icount shift=0 clocks
    at one count per instruction) must differ from the stepped count by the
    same few instructions on every tick, or the report fails;
  * a cycle estimate for a real STM32F405 at 168 MHz with 5 wait states
    (cycle_model.py) of every tick's trace, the share of a 1 ms tick it
    takes, and the highest control rate at which it stays under 25 %;
  * a static bound of the interrupt stack of the board image: each
    function's frame from its prologue (push, vpush, sub sp) and the
    deepest path of the linked call graph, each exception frame 108 B
    (104 B with the FP context, 4 B of alignment), the handlers nested as
    their priorities allow (fja_board_hw.h's FJA_BOARD_PRIO_*, checked
    against the running image's NVIC: the report fails when they differ);
    an indirect call reaches
    the functions the image's sources store in the member it calls through
    (`.send = can_send`), and every function whose address escapes
    otherwise; this holds for every path, those no scenario takes
    included;
  * the same static bound of the thread stack (main: the boot's parameter
    load, the application's init, a parameter save), with the CAN
    interrupts' nesting on top, against the stack the linker script
    reserves;
  * flash and RAM of the board image, from its link map, split into project
    code (firmware/, hal/, board) and library code (newlib, libgcc);
  * with --joint biss19 only the tick figures, for the 19-bit BiSS-C joint
    encoder beside the AS5047P: each run boots the unmodified image on a
    stored parameter record of the board's defaults with that encoder
    (fja_pil_record, written into the emulated parameter sector), the
    BiSS-C sensor's frames and the SPI modelled (board_run.py); the rows of
    both, their difference per scenario (worst tick, mean per tick) and the
    cycle estimates with each request's time on the wire, and with
    --profile-inline the source functions whose instructions differ most
    between the two.  It fails unless
    the image booted on the record, and read one frame a tick, every one
    decoded good, the last position the one sent; --biss-crc-error breaks
    the sensor's CRC from the first measured tick, which must fault it;
  * with --cia402-image only the tick figures of the CiA 402 board image,
    zero_torque and torque by default: the image as built, a CiA 402 drive
    modelled on its bus (cia402_drive.py: its start-up by NMT and SDO, the
    heartbeat, the PDOs, the power state machine), the bxCAN transmit
    mailboxes holding their frames until the next tick; every tick
    single-stepped from the start-up on, the last --ticks counted.  It
    fails unless the start-up ends RUNNING, the drive reaches and stays in
    operation enabled, no send finds the mailboxes full and the scenario
    runs in its mode without a fault; --drive-identity-error has the drive
    answer a wrong vendor id, which must end the start-up FAILED;
  * with --check-memory only that, against the budgets (32,768 B of project
    code in flash, 8,192 B of RAM in total): exit 1 when either is over;
  * the helpers reachable from the board image's interrupt handlers and HAL
    parts (static call graph of the linked image, indirect HAL calls taken as
    reaching every function of the HAL part objects): no double-precision or
    soft-float helper may be among them.
Exit status: 0 when the report was produced (targets missed are printed as
SHORT, they do not fail it), 1 when the image did not run its scenarios as
described or its own tick count disagrees with the stepped one.
"""

import argparse
import bisect
import functools
import os
import re
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import board_run  # noqa: E402
import cia402_drive  # noqa: E402
import cycle_model  # noqa: E402

# Burst scenario, board image: instructions of the whole step and of the
# controller, bytes otherwise (docs/compute.md).
TARGETS = {"app_max": 1500, "ctrl_max": 440, "flash_project": 32 * 1024, "ram_total": 8 * 1024,
           "isr_stack": 512}
CPU_HZ = 168e6
TICK_S = 1e-3
CPU_SHARE_MAX = 0.25

FORBIDDEN = re.compile(r"^(__aeabi_(d\w*|\w+2d|l2f|ul2f|f2lz|f2ulz|l2d|ul2d)|"
                       r"__(add|sub|mul|div|neg)(s|d)f3|__float(un)?(di|si)(s|d)f|__fix(uns)?(s|d)fdi|"
                       r"__(extend|trunc)\w+|"
                       r"(sin|cos|tan|exp|log|pow|sqrt|fabs|floor|ceil|atan2?|fmod)$)")
SOFT_FLOAT_SINGLE = re.compile(r"^__aeabi_f\w+|^__(add|sub|mul|div)sf3$")


def verdict(value, limit):
    return "met" if value <= limit else "SHORT"


def _in(ranges):
    starts = [a for a, _ in ranges]

    def f(pc):
        i = bisect.bisect_right(starts, pc) - 1
        return i >= 0 and pc < ranges[i][1]
    return f


def _mmm(xs):
    return "%d/%d/%d" % (min(xs), round(sum(xs) / len(xs)), max(xs))


def print_profile(tools, image, traces, top):
    """Instructions per function (exclusive of its callees) over the traces,
    per tick."""
    syms = []
    for line in subprocess.run([tools + "nm", image], capture_output=True, text=True,
                               check=True).stdout.splitlines():
        f = line.split()
        if len(f) == 3 and f[1] in "tTW":
            syms.append((int(f[0], 16), f[2]))
    syms.sort()
    starts = [a for a, _ in syms]
    per = {}
    for tr in traces:
        for pc, _ in tr:
            name = syms[bisect.bisect_right(starts, pc) - 1][1]
            per[name] = per.get(name, 0) + 1
    print("\nBurst: instructions per tick by function of the linked image (exclusive; "
          "inlined code counts in the function it was inlined into)")
    for name, n in sorted(per.items(), key=lambda kv: -kv[1])[:top]:
        print("  %8.1f  %s" % (n / len(traces), name))


def inline_chains(tools, image, pcs):
    """{address: [function, ...]}: the source functions of each address, the
    innermost first, through every level of inlining (addr2line -i)."""
    out = subprocess.run([tools + "addr2line", "-e", image, "-f", "-i", "-a"] +
                         ["0x%x" % pc for pc in sorted(pcs)], capture_output=True, text=True,
                         check=True).stdout.splitlines()
    chains, cur, i = {}, None, 0
    while i < len(out):
        if re.match(r"^0x[0-9a-f]+$", out[i]):
            cur = int(out[i], 16)
            chains[cur] = []
            i += 1
            continue
        chains[cur].append(_base(out[i]))
        i += 2  # the function, then its file:line
    return chains


def inline_profile(tools, image, traces):
    """Instructions per tick by source function, through inlining: each
    address goes to the innermost source function its debug information
    names (exclusive), and counts for every function of its inline chain and
    of the chains of the calls it runs under (inclusive: a function with all
    it inlines and calls).  traces: {scenario: [trace of each tick]}.
    Returns {scenario: (exclusive, inclusive)}, each a list of one
    {function: instructions} per tick."""
    insn = board_run.instructions(tools, image)
    addrs = sorted(insn)
    next_insn = dict(zip(addrs, addrs[1:] + [addrs[-1] + 4]))
    chains = inline_chains(tools, image, {pc for trs in traces.values() for tr in trs
                                          for pc, _ in tr})
    out = {}
    for name, trs in traces.items():
        excl, incl = [], []
        for tr in trs:
            ex, inc = {}, {}
            outer, returns = [frozenset()], [None]  # the callers' functions, per call
            for pc, npc in tr:
                chain = chains.get(pc) or ["?"]
                ex[chain[0]] = ex.get(chain[0], 0) + 1
                here = outer[-1] | set(chain)
                for fn in here:
                    inc[fn] = inc.get(fn, 0) + 1
                if insn[pc][0] in ("bl", "blx"):
                    outer.append(frozenset(here))
                    returns.append(next_insn[pc])
                while returns[-1] is not None and npc == returns[-1]:
                    outer.pop()
                    returns.pop()
            excl.append(ex)
            incl.append(inc)
        out[name] = (excl, incl)
    return out


PROFILE_TITLES = ("exclusive (the innermost function)", "inclusive (with what it inlines and calls)")


def _mean(per):
    total = {}
    for d in per:
        for fn, n in d.items():
            total[fn] = total.get(fn, 0) + n
    return {fn: n / len(per) for fn, n in total.items()}


def print_profile_inline(tools, image, traces, top):
    """inline_profile's figures, per scenario: the top functions of its worst
    tick (the one with the most instructions), mean over the ticks and in
    that tick."""
    prof = inline_profile(tools, image, traces)
    for name, trs in traces.items():
        worst = max(range(len(trs)), key=lambda k: len(trs[k]))
        print("\n%s: instructions per tick by source function through inlining, mean over "
              "%d ticks / the worst tick (%d instructions)" % (name, len(trs), len(trs[worst])))
        for title, per in zip(PROFILE_TITLES, prof[name]):
            mean = _mean(per)
            print("  %s" % title)
            for fn in sorted(mean, key=lambda f: (-per[worst].get(f, 0), -mean[f]))[:top]:
                print("    %8.1f %6d  %s" % (mean[fn], per[worst].get(fn, 0), fn))


def print_profile_difference(tools, image, base, other, labels, top):
    """Per scenario, the source functions (through inlining) whose mean
    instructions per tick differ most between two runs of the same image:
    base and other {scenario: [trace of each tick]}, labels (base's, other's)."""
    pa = inline_profile(tools, image, base)
    pb = inline_profile(tools, image, other)
    for name in base:
        n_a = sum(len(t) for t in base[name]) / len(base[name])
        n_b = sum(len(t) for t in other[name]) / len(other[name])
        print("\n%s: %s less %s by source function through inlining, mean per tick "
              "(%+.1f instructions in all)" % (name, labels[1], labels[0], n_b - n_a))
        for title, per_a, per_b in zip(PROFILE_TITLES, pa[name], pb[name]):
            ma, mb = _mean(per_a), _mean(per_b)
            diff = {fn: mb.get(fn, 0.0) - ma.get(fn, 0.0) for fn in set(ma) | set(mb)}
            print("  %s: %s / %s / difference" % (title, labels[0], labels[1]))
            for fn in sorted(diff, key=lambda f: (-abs(diff[f]), f))[:top]:
                if abs(diff[fn]) < 0.05:
                    break
                print("    %8.1f %8.1f %+8.1f  %s" % (ma.get(fn, 0.0), mb.get(fn, 0.0), diff[fn],
                                                       fn))


def _tick_model(tools, image):
    attribute = {"app": _in(board_run.code_ranges(tools, image, "fja_app_step")),
                 "ctrl": _in(board_run.code_ranges(tools, image, "fja_ctrl_step"))}
    insn = board_run.instructions(tools, image)
    addrs = sorted(insn)
    size = dict(zip(addrs, [b - a for a, b in zip(addrs, addrs[1:])] + [4]))
    return attribute, insn, size


def run_scenarios(qemu, tools, image, n_ticks, joint=None, scenarios=board_run.SCENARIOS,
                  runner=None):
    """Run the scenarios on the board image (joint: None, the AS5047P on the
    image's defaults, or a board_run.StoredJoint) and print one row per
    scenario; fail (SystemExit) when one does not run as described.  runner:
    runner(name=, n_ticks=, attribute=) runs one scenario as
    board_run.run_scenario does (default: that, on the image).  Returns
    {scenario: {"tick", "app", "ctrl", "stack", "cycles": the worst tick's,
    "mean": {the same: mean per tick}, "trace": each tick's trace}}."""
    attribute, insn, size = _tick_model(tools, image)
    print("  %-12s %-16s %-16s %-16s %-18s" % ("scenario", "interrupt", "app step",
                                                 "controller step", "cycles (model)"))
    out, offsets = {}, set()
    run = runner or functools.partial(board_run.run_scenario, qemu, tools, image, joint=joint)
    for name in scenarios:
        ticks, tx, state, sent = run(name=name, n_ticks=n_ticks, attribute=attribute)
        biss = state if state is not None and "counts" in state else None
        model = cycle_model.Model(insn)
        cyc = [model.cycles(t["trace"], size.get) for t in ticks]
        offsets |= {t["tick"] - t["own"] for t in ticks}
        status = [(d, lo) for fid, d, lo in tx if fid == board_run.frame("STATUS")[0]]
        errors = sum(1 for fid, _, _ in tx if board_run.function_of(fid) == board_run.FN["ERROR"])
        faults = [lo & 0xFF for fid, _, lo in tx
                  if board_run.function_of(fid) == board_run.FN["FAULT"]]
        want_mode = 2 if name == "torque" else 1
        print("  %-12s %-16s %-16s %-16s %-18s STATUS mode %s fault %s, ERROR frames %d, "
              "FAULT causes %s" % (
                  name, _mmm([t["tick"] for t in ticks]), _mmm([t["app"] for t in ticks]),
                  _mmm([t["ctrl"] for t in ticks]), _mmm(cyc),
                  status[-1][1] & 0xFF if status else "-",
                  (status[-1][1] >> 16) & 0xFF if status else "-", errors, faults))
        if state is not None:
            print("  %-12s booted on %s" % ("", "the stored record" if state["boot"] == 0 else
                                            "boot status %d, not the stored record" %
                                            state["boot"]))
        if biss is not None:
            print("  %-12s BiSS-C: %d requests; the image counted %s; the last position it "
                  "decoded %d, the sensor sent %d" % (
                      "", len(sent), ", ".join("%s %d" % (v, n) for v, n in
                                               zip(board_run.BISS_VERDICTS, biss["counts"]) if n)
                      or "no verdict", biss["pos"], sent[-1][0] if sent else -1))
        if not status or status[-1][1] & 0xFF != want_mode or (status[-1][1] >> 16) & 0xFF:
            raise SystemExit("cost_report: scenario %s did not run in mode %d without a fault"
                             % (name, want_mode))
        if name == "burst" and errors != len(ticks):
            raise SystemExit("cost_report: burst: %d ERROR frames for %d malformed frames" %
                             (errors, len(ticks)))
        if state is not None and state["boot"] != 0:  # FJA_PARAMS_BOOT_STORED
            raise SystemExit("cost_report: scenario %s: the image did not boot on the stored "
                             "parameter record" % name)
        if biss is not None:
            # one request a tick, every one decoded good, the position the one sent
            if len(sent) != len(ticks) + board_run.SETUP_TICKS or \
                    biss["counts"][0] != len(sent) or sum(biss["counts"]) != len(sent) or \
                    biss["errors"] != 0 or biss["pos"] != sent[-1][0]:
                raise SystemExit("cost_report: scenario %s: the image did not read every BiSS-C "
                                 "frame as the sensor sent it" % name)
        out[name] = {k: max(t[k] for t in ticks) for k in ("tick", "app", "ctrl", "stack")}
        out[name]["cycles"] = max(cyc)
        out[name]["mean"] = {k: sum(t[k] for t in ticks) / len(ticks)
                             for k in ("tick", "app", "ctrl")}
        out[name]["mean"]["cycles"] = sum(cyc) / len(cyc)
        out[name]["trace"] = [t["trace"] for t in ticks]
    print("  main stack the tick interrupt used, its exception frame included, worst tick: %s" %
          ", ".join("%s %d B" % (n, w["stack"]) for n, w in out.items()))
    if len(offsets) != 1:
        raise SystemExit("cost_report: the image's own tick count (TIM5) differs from the "
                         "stepped count by %s instructions: not one constant" % sorted(offsets))
    print("  the image's own count of every tick (board.last_cycles) is the stepped count "
          "less %d instructions (the handler's entry before its TIM5 read, its return)" %
          offsets.pop())
    return out


def print_cycles(cyc_max):
    print("\nA real STM32F405 at 168 MHz, 5 wait states (cycle_model.py): worst tick %d "
          "cycles = %.1f us = %.2f %% of a 1 ms tick; the tick stays under %.0f %% of the CPU "
          "up to %.1f kHz" % (cyc_max, cyc_max / CPU_HZ * 1e6, 100.0 * cyc_max / (CPU_HZ * TICK_S),
                             100.0 * CPU_SHARE_MAX, CPU_SHARE_MAX * CPU_HZ / cyc_max / 1e3))


def report_ticks(qemu, tools, image, n_ticks, profile=0, profile_inline=0):
    """Run the scenarios on the board image; print instructions and cycles per
    tick.  Returns ({scenario: {"tick", "app", "ctrl": worst}}, worst cycles)."""
    print("The board image on %s -M netduinoplus2 -icount shift=0, under its gdbstub; "
          "%d ticks per scenario after the two set-up ticks, every one single-stepped" %
          (qemu, n_ticks))
    print("\nInstructions per tick, min / mean / max (STATUS every 10th tick, the image's "
          "own setting; one command frame per tick, four in burst, none in quiet)")
    worst = run_scenarios(qemu, tools, image, n_ticks)
    traces = {n: w["trace"] for n, w in worst.items()}
    cyc_max = max(w["cycles"] for w in worst.values())
    print_cycles(cyc_max)
    if profile:
        print_profile(tools, image, traces["burst"], profile)
    if profile_inline:
        print_profile_inline(tools, image, traces, profile_inline)
    return worst, cyc_max


CIA402_SCENARIOS = ("zero_torque", "torque")


def report_cia402(qemu, tools, image, n_ticks, scenarios=CIA402_SCENARIOS, identity_error=False,
                  profile_inline=0):
    """The CiA 402 board image's tick, on the image: each scenario boots it
    with a CiA 402 drive modelled on its bus (cia402_drive.py), runs the
    drive's start-up and the scenario's set-up, and counts n_ticks with the
    drive in operation enabled, every tick single-stepped (cia402_drive.py's
    run_scenario says why).
    identity_error: the drive answers a wrong vendor id (0x1018:1), so that
    the start-up must fail."""
    print("The CiA 402 board image on %s -M netduinoplus2 -icount shift=0, under its gdbstub, "
          "a CiA 402 drive modelled on its bus (cia402_drive.py%s); every tick single-stepped "
          "from the drive's start-up on (hal/cia402's SDO steps, then the scenario's set-up "
          "and the power state machine to operation enabled), then %d ticks per scenario "
          "counted" % (qemu, ", answering a wrong vendor id 0x1018:1" if identity_error
                       else "", n_ticks))
    print("\nInstructions per tick, min / mean / max (STATUS every 10th tick; one command frame "
          "per tick; every tick takes the drive's TPDO1, its heartbeat every 0x1017 ms and "
          "TPDO2 on a change or its event timer, and sends RPDO1 and SYNC through the bxCAN "
          "mailboxes)")
    worst = run_scenarios(qemu, tools, image, n_ticks, scenarios=scenarios,
                          runner=functools.partial(cia402_drive.run_scenario, qemu, tools, image,
                                                   identity_error=identity_error))
    print_cycles(max(w["cycles"] for w in worst.values()))
    if profile_inline:
        print_profile_inline(tools, image, {n: w["trace"] for n, w in worst.items()},
                             profile_inline)


BISS_BITS = 19
SPI_WIRE_US = {"AS5047P": 2 * 16 / 5.25, "BiSS-C": 3 * 16 / 2.625}  # frames x bits / MHz


def make_record(record_tool, bits, path):
    subprocess.run([record_tool, "--joint-bits", str(bits), "--out", path], check=True)
    with open(path, "rb") as f:
        return f.read()


def report_joint(qemu, tools, image, n_ticks, record_tool, scenarios, crc_error=False,
                 profile_inline=0):
    """The board image with the 19-bit BiSS-C joint encoder beside the
    AS5047P: each on a stored parameter record of the board's defaults with
    that encoder (fja_pil_record), so the two runs differ in the joint
    encoder alone.  crc_error: the BiSS-C run only, its sensor's CRC broken
    from the first measured tick (the image must fault).  profile_inline: N,
    also the N source functions whose instructions differ most."""
    import tempfile
    with tempfile.TemporaryDirectory() as tmp:
        rec = {b: make_record(record_tool, b, os.path.join(tmp, "rec%d.bin" % b))
               for b in (14, BISS_BITS)}
    print("The board image on %s -M netduinoplus2 -icount shift=0, under its gdbstub; "
          "%d ticks per scenario after the two set-up ticks, every one single-stepped; "
          "each run on a stored parameter record (%s) of the board's defaults with its "
          "joint encoder" % (qemu, n_ticks, os.path.basename(record_tool)))
    runs = [("BiSS-C", board_run.StoredJoint(
        BISS_BITS, rec[BISS_BITS], board_run.SETUP_TICKS if crc_error else None))]
    if not crc_error:
        runs.insert(0, ("AS5047P", board_run.StoredJoint(14, rec[14])))
    res = {}
    for label, joint in runs:
        print("\n%s, %d-bit joint encoder%s: instructions per tick, min / mean / max" % (
            label, joint.bits, ", its CRC broken from the first measured tick" if crc_error
            else ""))
        res[label] = run_scenarios(qemu, tools, image, n_ticks, joint, scenarios)
    if crc_error:
        raise SystemExit("cost_report: the image ran with a broken BiSS-C CRC and no fault")
    a, b = res["AS5047P"], res["BiSS-C"]
    print("\nBiSS-C %d-bit less AS5047P, worst tick / mean per tick" % BISS_BITS)
    print("  %-12s %-16s %-16s %-16s %-18s" % ("scenario", "interrupt", "app step",
                                                 "controller step", "cycles (model)"))
    for name in scenarios:
        print("  %-12s %s" % (name, " ".join(
            "%-16s" % ("%+d / %+.1f" % (b[name][k] - a[name][k],
                                         b[name]["mean"][k] - a[name]["mean"][k]))
            for k in ("tick", "app", "ctrl", "cycles"))))
    for label in ("AS5047P", "BiSS-C"):
        cyc = max(w["cycles"] for w in res[label].values())
        wire = SPI_WIRE_US[label]
        print("%s: worst tick %d cycles = %.1f us at 168 MHz (the SPI taking no time); with "
              "the %.1f us its request takes on the wire, polled in the tick, at most %.1f us "
              "= %.2f %% of a 1 ms tick" % (label, cyc, cyc / CPU_HZ * 1e6, wire,
                                             cyc / CPU_HZ * 1e6 + wire,
                                             (cyc / CPU_HZ * 1e6 + wire) / 10.0))
    if profile_inline:
        print_profile_difference(tools, image, {n: a[n]["trace"] for n in scenarios},
                                 {n: b[n]["trace"] for n in scenarios}, ("AS5047P", "BiSS-C"),
                                 profile_inline)


def parse_map(path):
    """Sizes of the input sections per output section, split project / library."""
    sizes = {}
    section = None
    pending = None
    rx_in = re.compile(r"^ (\S+)\s+0x([0-9a-f]+)\s+0x([0-9a-f]+)\s+(\S.*)$")
    rx_cont = re.compile(r"^\s+0x([0-9a-f]+)\s+0x([0-9a-f]+)\s+(\S.*)$")
    rx_fill = re.compile(r"^ \*fill\*\s+0x([0-9a-f]+)\s+0x([0-9a-f]+)")
    with open(path) as f:
        for line in f:
            line = line.rstrip("\n")
            if line.startswith("Linker script and memory map"):
                section = None
            m = re.match(r"^(\.[\w.]+)\s+0x([0-9a-f]+)\s+0x([0-9a-f]+)", line) or \
                re.match(r"^(\.[\w.]+)$", line)
            if m and not line.startswith(" "):
                section = m.group(1)
                pending = None
                continue
            if section is None:
                continue
            m = rx_fill.match(line)
            if m:
                kind = "stack" if section == ".stack" else "padding"
                sizes.setdefault((section, kind), 0)
                sizes[(section, kind)] += int(m.group(2), 16)
                continue
            m = rx_in.match(line)
            obj = None
            if m and int(m.group(2), 16) != 0:
                size, obj = int(m.group(3), 16), m.group(4)
            elif re.match(r"^ \S+$", line):
                pending = line
                continue
            elif pending is not None:
                m = rx_cont.match(line)
                if m and int(m.group(1), 16) != 0:
                    size, obj = int(m.group(2), 16), m.group(3)
                pending = None
            if obj is None or size == 0:
                continue
            kind = "library" if obj.startswith("/usr/") else "project"
            sizes.setdefault((section, kind), 0)
            sizes[(section, kind)] += size
    return sizes


def report_memory(map_path):
    s = parse_map(map_path)
    flash_sections = (".isr_vector", ".text", ".ARM.exidx", ".init_array", ".fini_array", ".data")
    ram_sections = (".data", ".bss", ".stack")

    def total(secs, kind):
        return sum(v for (sec, k), v in s.items() if sec in secs and k == kind)
    fp, fl, fpad = (total(flash_sections, k) for k in ("project", "library", "padding"))
    rp, rl, rpad, stack = (total(ram_sections, k)
                           for k in ("project", "library", "padding", "stack"))
    print("\nBoard image (%s)" % map_path)
    print("  flash: project %d B, library %d B, padding %d B, total %d B" % (fp, fl, fpad,
                                                                         fp + fl + fpad))
    print("  RAM:   project %d B, library %d B, main stack (reserved) %d B, padding %d B, "
          "total %d B" % (rp, rl, stack, rpad, rp + rl + stack + rpad))
    return fp, rp + rl + stack + rpad, stack


@functools.lru_cache(maxsize=None)
def address_taken_functions(tools, image):
    """Functions whose (Thumb) address appears as a word in .text or .data."""
    syms = subprocess.run([tools + "nm", "--defined-only", image], capture_output=True,
                          text=True, check=True).stdout
    funcs = {}
    for line in syms.splitlines():
        f = line.split()
        if len(f) == 3 and f[1] in "Tt":
            funcs[int(f[0], 16) | 1] = f[2]
    dump = subprocess.run([tools + "objdump", "-s", "-j", ".text", "-j", ".data", image],
                          capture_output=True, text=True, check=True).stdout
    data = bytearray()
    for line in dump.splitlines():
        m = re.match(r"^ ([0-9a-f]+) ((?:[0-9a-f]{2,8} ){1,4})", line)
        if m:
            data += bytes.fromhex(m.group(2).replace(" ", ""))
        elif line.startswith("Contents of section"):
            data += b"\0\0\0\0"  # keep sections apart
    found = set()
    for i in range(0, len(data) - 3, 2):  # halfword-aligned literals and tables
        w = int.from_bytes(data[i:i + 4], "little")
        if w in funcs:
            found.add(funcs[w])
    return found


@functools.lru_cache(maxsize=None)
def disassembly(tools, image):
    """The linked image's functions, parsed once: (frames, calls, indirect).
    frames: bytes each function's stack-lowering instructions take (push,
    stmdb sp!, vpush, sub sp, str pre-indexed); calls: the functions each one
    reaches by bl or a branch to another function; indirect: the functions
    that call through a register (blx/bx other than bx lr), each with the
    addresses of those calls."""
    dis = subprocess.run([tools + "objdump", "-d", "--no-show-raw-insn", image],
                         capture_output=True, text=True, check=True).stdout
    frames, calls, indirect, cur = {}, {}, {}, None
    for line in dis.splitlines():
        m = re.match(r"^[0-9a-f]+ <([^>]+)>:$", line)
        if m:
            cur = m.group(1)
            frames[cur], calls[cur] = 0, set()
            continue
        f = line.split("\t")
        if cur is None or len(f) < 2:
            continue
        op, args = f[1].strip(), (f[2] if len(f) > 2 else "")
        regs = re.search(r"\{([^}]*)\}", args)
        if op.startswith("push") or (op.startswith("stmdb") and args.startswith("sp!")):
            frames[cur] += 4 * _count_regs(regs.group(1))
        elif op.startswith("vpush"):
            frames[cur] += (8 if "d" in regs.group(1) else 4) * _count_regs(regs.group(1))
        elif re.match(r"sub(w|\.w)?$", op) and re.match(r"sp, (sp, )?#\d+", args):
            frames[cur] += int(re.search(r"#(\d+)", args).group(1))
        elif op.startswith("str") and re.match(r"\w+, \[sp, #-\d+\]!", args):
            frames[cur] += int(re.search(r"#-(\d+)", args).group(1))
        m = re.match(r"(bl|b|b[a-z]{2})(\.n|\.w)?$", op)
        t = re.search(r"<([^>+]+)(\+0x[0-9a-f]+)?>", args)
        if m and t and t.group(1) != cur:
            calls[cur].add(t.group(1))
        if (op.startswith("blx") or (op.startswith("bx") and not args.startswith("lr"))) \
                and "<" not in args:
            indirect.setdefault(cur, []).append(int(line.split(":")[0], 16))
    return frames, calls, indirect


def call_graph_check(tools, image, map_path):
    calls = disassembly(tools, image)[1]
    # Roots: the interrupt handlers and every function of the objects whose
    # functions the application reaches through the HAL's function tables.
    roots = {"TIM4_IRQHandler", "CAN1_RX0_IRQHandler", "CAN1_SCE_IRQHandler"}
    hal_objs = ("fja_board.c.obj", "fja_bxcan.c.obj", "fja_hal_stm32_sense.c.obj",
                "fja_can_ring.c.obj", "fja_hal_pil.c.obj")
    with open(map_path) as f:
        text = f.read()
    for m in re.finditer(r"^ \.text\.(\S+)\s*\n?\s+0x[0-9a-f]+\s+0x[0-9a-f]+\s+(\S+)$", text,
                         re.M):
        if m.group(2).endswith(hal_objs):
            roots.add(m.group(1))
    # Under link-time optimisation those objects' functions are merged into
    # others (or renamed), so the map no longer names them: every function
    # whose address is stored in the image outside the vector table (a HAL
    # part's table, a callback set at boot, a literal address) is a root too.
    roots |= address_taken_functions(tools, image)
    seen, todo = set(), [r for r in roots if r in calls]
    while todo:
        f = todo.pop()
        if f in seen:
            continue
        seen.add(f)
        todo.extend(calls.get(f, ()))
    bad = sorted(f for f in seen if FORBIDDEN.match(f))
    helpers = sorted(f for f in seen if f.startswith("__") and f not in bad)
    print("\nTick path of the board image: %d functions reachable from the interrupt handlers "
          "and the HAL parts" % len(seen))
    print("  other helpers reached: %s" % (", ".join(helpers) or "none"))
    if bad:
        print("  double-precision or soft-float helpers: %s  SHORT" % ", ".join(bad))
        for f in sorted(seen):
            hit = sorted(c for c in calls.get(f, ()) if c in bad)
            if hit:
                print("    %s calls %s" % (f, ", ".join(hit)))
    else:
        print("  double-precision or soft-float helpers: none  met")
    return bad


EXC_FRAME_BYTES = 104 + 4  # 26 words with the FP context, 4 B of 8-byte alignment
# Each interrupt handler of the board image, the name of its priority in
# fja_board_hw.h (FJA_BOARD_PRIO_<name>) and its NVIC interrupt number.
HANDLERS = (("TIM4_IRQHandler", "TICK", board_run.IRQ_TIM4),
            ("CAN1_SCE_IRQHandler", "CAN_SCE", board_run.IRQ_CAN1_SCE),
            ("CAN1_RX0_IRQHandler", "CAN_RX0", board_run.IRQ_CAN1_RX0))
THREAD = "main"


def handler_priorities(override=None):
    """{handler: NVIC priority}: the FJA_BOARD_PRIO_* lines of fja_board_hw.h,
    which fja_board_start_tick sets (check_priorities compares them with the
    running image's NVIC); override: {handler: priority} on top of them."""
    with open(PRIO_HEADER) as f:
        text = f.read()
    prios = {}
    for h, name, _ in HANDLERS:
        m = re.search(r"^#define FJA_BOARD_PRIO_%s\s+(\d+)u?\s*$" % name, text, re.M)
        if not m:
            raise SystemExit("cost_report: %s defines no FJA_BOARD_PRIO_%s" % (PRIO_HEADER, name))
        prios[h] = int(m.group(1))
    prios.update(override or {})
    return prios


def check_priorities(qemu, tools, image):
    """Boot the image to its first tick and read each handler's priority off
    its NVIC; fail (SystemExit) unless it is what fja_board_hw.h says, which
    the stack bound assumes."""
    want = handler_priorities()
    got = board_run.nvic_priorities(qemu, tools, image, [irq for _, _, irq in HANDLERS])
    got = {h: got[irq] for h, _, irq in HANDLERS}
    print("\nNVIC priorities of the running image: %s" %
          ", ".join("%s %d" % (h.replace("_IRQHandler", ""), got[h]) for h, _, _ in HANDLERS))
    if got != want:
        raise SystemExit("cost_report: the image's NVIC priorities %s are not fja_board_hw.h's %s"
                         % (got, want))
    print("  as fja_board_hw.h says (FJA_BOARD_PRIO_*), which the stack bound assumes")


def interrupt_nesting(bound, prios, without=()):
    """The deepest the interrupts can stack: an interrupt preempts only those
    of a lower priority (a higher number), so the deepest handler of each
    priority level, with its exception frame, stacks on the level below.
    bound: stack_bound's; prios: {handler: priority}; without: handlers
    left out.  Returns (bytes, the chain's handlers, the lowest priority
    first)."""
    levels = {}
    for h, _, _ in HANDLERS:
        if h in without:
            continue
        d = bound[h][0] + EXC_FRAME_BYTES
        if prios[h] not in levels or d > levels[prios[h]][0]:
            levels[prios[h]] = (d, h)
    chain = [levels[p] for p in sorted(levels, reverse=True)]
    return sum(d for d, _ in chain), [h for _, h in chain]


def _count_regs(reglist):
    n = 0
    for part in reglist.split(","):
        m = re.match(r"\s*[a-z]+(\d+)-[a-z]+(\d+)", part)
        n += int(m.group(2)) - int(m.group(1)) + 1 if m else 1
    return n


SOURCE_DIRS = ("firmware", "hal")
REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
PRIO_HEADER = os.path.join(REPO, "firmware", "board", "stm32f405", "fja_board_hw.h")
MEMBER_CALL = re.compile(r"(?:->|\.)\s*(\w+)\s*\(")
MEMBER_SET = re.compile(r"(?:->|\.)\s*(\w+)\s*=(?!=)\s*([^;,}]*)")
IDENT = re.compile(r"[A-Za-z_]\w*")


def _base(name):
    """A function's source name: GCC's clone suffixes (.constprop.0, .isra.0,
    .part.0, .lto_priv.0) dropped."""
    return name.split(".")[0]


@functools.lru_cache(maxsize=None)
def image_sources(map_path):
    """The project sources linked into the image: the .c file of every
    object its link map names (found under firmware/ and hal/), and every
    header those include, transitively."""
    by_name = {}
    for top in SOURCE_DIRS:
        for root, _, files in os.walk(os.path.join(REPO, top)):
            for fname in files:
                if fname.endswith((".c", ".h")):
                    by_name.setdefault(fname, []).append(os.path.join(root, fname))
    with open(map_path) as f:
        objs = set(re.findall(r"(\w+\.c)\.obj", f.read()))
    todo = [p for o in sorted(objs) for p in by_name.get(o, [])]
    seen = set()
    while todo:
        p = todo.pop()
        if p in seen:
            continue
        seen.add(p)
        with open(p, errors="replace") as f:
            for inc in re.findall(r'^\s*#\s*include\s*"([^"]+)"', f.read(), re.M):
                todo.extend(by_name.get(os.path.basename(inc), []))
    return tuple(sorted(seen))


@functools.lru_cache(maxsize=None)
def pointer_targets(names, sources):
    """Which of the address-taken functions `names` (source names) each
    function-pointer member may hold, from the image's sources: a function
    named on the right of `.member =` or `->member =` (a designated
    initialiser, an assignment, a choice between it and NULL) goes to that
    member.  Returns ({member: {function}}, escaping): a named function
    used any other way (passed as an argument, stored in a variable, a
    positional initialiser) escapes, and every indirect call may reach it."""
    names = set(names)
    members, escaping = {}, set()
    for path in sources:
        with open(path, errors="replace") as f:
            text = re.sub(r"/\*.*?\*/|//[^\n]*", " ", f.read(), flags=re.S)
        stored = set()  # where a member store names a function
        for m in MEMBER_SET.finditer(text):
            for im in IDENT.finditer(m.group(2)):
                if im.group(0) in names:
                    members.setdefault(m.group(1), set()).add(im.group(0))
                    stored.add(m.start(2) + im.start())
        for m in re.finditer(r"\b(%s)\b" % "|".join(sorted(names)), text):
            after = text[m.end():m.end() + 40].lstrip()
            before = text[max(0, m.start() - 2):m.start()]
            # a call or a definition, a member's name, a pointer's
            # declarator (*name), or the function a member store names
            if after.startswith("(") or before.endswith((".", "->", "*")) or \
                    m.start() in stored:
                continue
            escaping.add(m.group(1))
    return members, escaping


@functools.lru_cache(maxsize=None)
def indirect_targets(tools, image):
    """The functions each function's indirect calls may reach: {function:
    (set of function names, how resolved)}.  Each call's source line (the
    innermost inlined one the debug information gives for its address)
    names the member it calls through (`api->send(`, `cfg->urgent(`); the
    call may reach what pointer_targets says that member holds, and every
    escaping function (a member nothing is stored in holds NULL or an
    escaping function: a function's address reaches memory only through a
    store that names it or by escaping).  A call whose line names no member
    may reach every address-taken function."""
    _, _, indirect = disassembly(tools, image)
    taken = address_taken_functions(tools, image)
    by_base = {}
    for f in taken:
        by_base.setdefault(_base(f), set()).add(f)
    members, escaping = pointer_targets(
        frozenset(by_base), image_sources(re.sub(r"\.elf$", ".map", image)))
    sites = sorted(a for addrs in indirect.values() for a in addrs)
    lines = {}
    if sites:
        out = subprocess.run([tools + "addr2line", "-a", "-i", "-e", image] +
                             ["%x" % a for a in sites], capture_output=True, text=True,
                             check=True).stdout.splitlines()
        cur = None
        for line in out:
            if line.startswith("0x"):
                cur = int(line, 16)
            elif cur is not None and cur not in lines:
                lines[cur] = line.split(" ")[0]  # the innermost location comes first
    cache = {}

    def source_line(loc):
        path, _, num = loc.rpartition(":")
        if not num.isdigit():
            return None
        if path not in cache:
            try:
                with open(path, errors="replace") as f:
                    cache[path] = f.read().splitlines()
            except OSError:
                cache[path] = []
        text = cache[path]
        n = int(num)
        return text[n - 1] if 0 < n <= len(text) else None

    result = {}
    for fn, addrs in indirect.items():
        reach, how = set(), []
        for a in addrs:
            src = source_line(lines.get(a, "?"))
            called = MEMBER_CALL.findall(src) if src else []
            if not called:
                reach |= taken
                how.append("any")
                continue
            held = set().union(*(members.get(m, set()) for m in called))
            for b in held | escaping:
                reach |= by_base[b]
            how.append("/".join(sorted(set(called))))
        result[fn] = (reach, how)
    return result


@functools.lru_cache(maxsize=None)
def stack_bound(tools, image, extra=None):
    """Static worst-case stack of each interrupt handler of the image, in bytes
    without the exception frame: {handler: (bytes, path)}.  A function's frame
    is the sum of every stack-lowering instruction in it (push, stmdb sp!,
    vpush, sub sp, str lr pre-indexed), an over-estimate where a function
    pushes on two paths.  Calls are bl and branches to another function; an
    indirect call (blx/bx through a register) may reach the functions that
    indirect_targets resolves for it from the sources' stores into the
    member it calls through; a cycle closed only through an indirect call
    is not followed (no HAL part calls back into itself), a cycle of direct
    calls is an error.  extra: (member, bytes), a function of that frame
    assumed stored in that member (the check that a deeper path is found)."""
    frames, calls, _ = disassembly(tools, image)
    targets = dict(indirect_targets(tools, image))
    if extra is not None:
        member, size = extra
        frames = dict(frames, **{"<assumed %s>" % member: size})
        for fn in list(targets):
            reach, how = targets[fn]
            if member in "/".join(how).split("/") or "any" in how:
                targets[fn] = (reach | {"<assumed %s>" % member}, how)

    def deepest(fn, path):
        # path: ((caller, its call was indirect), ...) from the handler down
        names = [f for f, _ in path]
        if fn in names:
            if any(ind for _, ind in path[names.index(fn):]):
                return 0, []  # a cycle only through an indirect call
            raise SystemExit("cost_report: recursion through %s: no static stack bound" % fn)
        best, trail = 0, []
        for c in calls.get(fn, ()):
            d, p = deepest(c, path + ((fn, False),))
            if d > best:
                best, trail = d, p
        for c in sorted(targets.get(fn, (set(), []))[0]):
            d, p = deepest(c, path + ((fn, True),))
            if d > best:
                best, trail = d, ["*"] + p
        return frames.get(fn, 0) + best, ["%s %d" % (fn, frames.get(fn, 0))] + trail

    return {h: deepest(h, ()) for h in [h for h, _, _ in HANDLERS] + [THREAD]}


def report_stack_bound(tools, image, extra=None, prios=None):
    """Print the static stack bounds; prios: {handler: priority}
    (handler_priorities).  Returns (the tick interrupt with its frame, the
    interrupts' deepest nesting at their priorities, the thread)."""
    b = stack_bound(tools, image, extra)
    prios = prios or handler_priorities()
    print("\nInterrupt stack of the board image, static bound (every path; an exception "
          "frame is %d B):" % EXC_FRAME_BYTES)
    for h, _, _ in HANDLERS:
        print("  %-20s priority %d: %4d B  %s" % (h, prios[h], b[h][0], " > ".join(b[h][1])))
    tick = b["TIM4_IRQHandler"][0] + EXC_FRAME_BYTES
    nested, chain = interrupt_nesting(b, prios)
    print("  the control interrupt with its frame: %d B; the interrupts nested as their "
          "priorities allow (each preempts only lower priorities), each with its frame: %d B "
          "(%s)" % (tick, nested, " < ".join(chain)))
    print("  thread (%s): %d B  %s" % (THREAD, b[THREAD][0], " > ".join(b[THREAD][1])))
    return tick, nested, b[THREAD][0]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--qemu", default="qemu-system-arm")
    ap.add_argument("--tools", default="arm-none-eabi-")
    ap.add_argument("--ticks", type=int, default=30,
                    help="ticks per scenario after its two set-up ticks, each single-stepped "
                         "(about a second each)")
    ap.add_argument("--profile", type=int, default=0, metavar="N",
                    help="also print the N functions that take the most instructions in "
                         "the burst scenario")
    ap.add_argument("--profile-inline", type=int, default=0, metavar="N",
                    help="also print, per scenario, the N source functions that take the most "
                         "instructions in its worst tick, through inlining (addr2line -i): "
                         "exclusive (the innermost function of each address) and inclusive "
                         "(with what each inlines and calls), mean per tick and worst tick; "
                         "with --joint biss19 the N whose mean differs most between the two "
                         "encoders")
    ap.add_argument("--board-image")
    ap.add_argument("--cia402-image", metavar="ELF",
                    help="instead of the board image's report: the tick figures of the CiA 402 "
                         "board image (fja_stm32f405_cia402.elf), a CiA 402 drive modelled on its "
                         "bus (cia402_drive.py), for --scenarios (default zero_torque,torque); "
                         "exit 1 when the drive's start-up does not end RUNNING, the drive does "
                         "not reach operation enabled, or a scenario does not run in its mode "
                         "without a fault")
    ap.add_argument("--drive-identity-error", action="store_true",
                    help="with --cia402-image: the modelled drive answers a wrong vendor id "
                         "(0x1018:1): the image's start-up must fail (the report then fails)")
    ap.add_argument("--check-stack", action="store_true",
                    help="only the static stack bounds of the board image; exit 1 when the "
                         "thread's deepest path with the CAN interrupts nested on it as their "
                         "priorities allow (fja_board_hw.h; the tick is masked in a parameter "
                         "save and not started at boot) does not fit in the stack the linker "
                         "script reserves, or when the interrupts nested as their priorities "
                         "allow, each with its exception frame, are over the interrupt "
                         "stack's target")
    ap.add_argument("--fit-only", action="store_true",
                    help="with --check-stack: exit 1 only when the stack does not fit; the "
                         "interrupts' bound is printed against the board image's target but "
                         "not enforced (an image with other targets: the CiA 402 image)")
    ap.add_argument("--assume-priorities", metavar="HANDLER=P[,HANDLER=P]",
                    help="with --check-stack: take these NVIC priorities instead of "
                         "fja_board_hw.h's (e.g. CAN1_RX0_IRQHandler=0,CAN1_SCE_IRQHandler=1: "
                         "both CAN interrupts preempting the tick, a nesting the check must "
                         "find over its target)")
    ap.add_argument("--assume-member", metavar="MEMBER:BYTES",
                    help="with --check-stack: assume a function of a BYTES frame stored in "
                         "the function-pointer member MEMBER (a deeper path the check must "
                         "find, e.g. send:200)")
    ap.add_argument("--check-memory", action="store_true",
                    help="only the board image's memory from its link map; exit 1 when its "
                         "project code in flash is over --flash-limit or its RAM in total "
                         "(the reserved stack included) is over --ram-limit")
    ap.add_argument("--flash-limit", type=int, default=TARGETS["flash_project"], metavar="B",
                    help="with --check-memory: the project code's flash budget (default "
                         "%(default)s B)")
    ap.add_argument("--ram-limit", type=int, default=TARGETS["ram_total"], metavar="B",
                    help="with --check-memory: the RAM budget (default %(default)s B)")
    ap.add_argument("--check-tick-path", action="store_true",
                    help="only the helper check of the board image's tick path; exit 1 when a "
                         "double-precision or soft-float helper is on it")
    ap.add_argument("--joint", choices=("as5047p", "biss19"), default="as5047p",
                    help="biss19: the scenarios with the 19-bit BiSS-C joint encoder beside "
                         "the AS5047P, each on a stored parameter record with its encoder "
                         "(board_run.py models the BiSS-C sensor and the SPI), and their "
                         "difference per tick; the tick figures only")
    ap.add_argument("--record-tool", default=os.path.join(REPO, "build", "host", "tools", "pil",
                                                          "fja_pil_record"),
                    help="with --joint biss19: the host program that writes the parameter "
                         "record (default: %(default)s)")
    ap.add_argument("--biss-crc-error", action="store_true",
                    help="with --joint biss19: the BiSS-C run only, the sensor's CRC broken "
                         "from the first measured tick: the image must fault (the report "
                         "then fails)")
    ap.add_argument("--scenarios",
                    help="with --joint biss19 (default: all four) or --cia402-image: the "
                         "scenarios to run, comma-separated")
    a = ap.parse_args()
    if a.ticks < 10:
        ap.error("--ticks: at least 10, so that each scenario sends a STATUS frame to check")
    if a.ticks > 90:
        ap.error("--ticks: at most 90, so that the quiet scenario ends within the command "
                 "timeout (100 ticks) of its set-up")
    scen = tuple(a.scenarios.split(",")) if a.scenarios else \
        CIA402_SCENARIOS if a.cia402_image else board_run.SCENARIOS
    if not scen or any(n not in board_run.SCENARIOS for n in scen):
        ap.error("--scenarios: a comma-separated choice of %s" % ", ".join(board_run.SCENARIOS))
    if a.cia402_image:
        report_cia402(a.qemu, a.tools, a.cia402_image, a.ticks, scen, a.drive_identity_error,
                      a.profile_inline)
        return 0
    if not a.board_image:
        ap.error("--board-image or --cia402-image is required")
    board_map = re.sub(r"\.elf$", ".map", a.board_image)
    if a.joint == "biss19":
        report_joint(a.qemu, a.tools, a.board_image, a.ticks, a.record_tool, scen,
                     a.biss_crc_error, a.profile_inline)
        return 0
    if a.check_stack:
        extra = None
        if a.assume_member:
            member, _, size = a.assume_member.partition(":")
            extra = (member, int(size))
        override = {}
        for item in (a.assume_priorities or "").split(","):
            if item:
                h, _, p = item.partition("=")
                if h not in {n for n, _, _ in HANDLERS} or not p.isdigit():
                    ap.error("--assume-priorities: HANDLER=P with HANDLER one of %s" %
                             ", ".join(n for n, _, _ in HANDLERS))
                override[h] = int(p)
        _, _, stack_reserved = report_memory(board_map)
        prios = handler_priorities(override)
        _, nested, thread = report_stack_bound(a.tools, a.board_image, extra, prios)
        # the thread's deepest path is the boot's parameter load (the tick
        # not started) or a save (the tick masked): the other interrupts on it
        can = interrupt_nesting(stack_bound(a.tools, a.board_image, extra), prios,
                                without=("TIM4_IRQHandler",))[0]
        fits = thread + can <= stack_reserved
        print("thread %d B + CAN interrupts nested %d B = %d B, reserved %d B: %s" % (
            thread, can, thread + can, stack_reserved, "fits" if fits else "DOES NOT FIT"))
        print("interrupt stack %d B, the interrupts nested with their frames, target %d B: %s" % (
            nested, TARGETS["isr_stack"], verdict(nested, TARGETS["isr_stack"])))
        return 0 if fits and (a.fit_only or nested <= TARGETS["isr_stack"]) else 1
    if a.check_memory:
        flash_project, ram_total, _ = report_memory(board_map)
        ok = True
        for name, v, lim in (("project code in flash", flash_project, a.flash_limit),
                             ("RAM in total with the stack", ram_total, a.ram_limit)):
            print("%s %d B, budget %d B: %s" % (name, v, lim, verdict(v, lim)))
            ok = ok and v <= lim
        return 0 if ok else 1
    if a.check_tick_path:
        return 1 if call_graph_check(a.tools, a.board_image, board_map) else 0
    worst, cyc_max = report_ticks(a.qemu, a.tools, a.board_image, a.ticks, a.profile,
                                  a.profile_inline)
    check_priorities(a.qemu, a.tools, a.board_image)
    flash_project, ram_total, stack_reserved = report_memory(board_map)
    bad = call_graph_check(a.tools, a.board_image, board_map)
    isr_bound, isr_nested, thread_bound = report_stack_bound(a.tools, a.board_image)
    print("\nTargets (board image; instructions in the burst scenario)")
    rows = [("whole step, worst tick [instr]", worst["burst"]["app"], TARGETS["app_max"]),
            ("controller step, worst tick [instr]", worst["burst"]["ctrl"], TARGETS["ctrl_max"]),
            ("project code in flash [B]", flash_project, TARGETS["flash_project"]),
            ("RAM in total with the stack [B]", ram_total, TARGETS["ram_total"]),
            ("interrupt stack, deepest in the scenarios [B]",
             max(w["stack"] for w in worst.values()), TARGETS["isr_stack"]),
            ("  static bound of the tick, every path [B]", isr_bound, TARGETS["isr_stack"]),
            ("  the interrupts nested at their priorities", isr_nested, TARGETS["isr_stack"]),
            ("thread stack, static bound [B]", thread_bound, stack_reserved)]
    for name, v, lim in rows:
        print("  %-46s %8d  (target <= %d)  %s" % (name, v, lim, verdict(v, lim)))
    share = cyc_max / (CPU_HZ * TICK_S)
    print("  %-46s %7.1f%%  (target <= %.0f%%)  %s" % (
        "worst tick's share of 1 ms at 168 MHz", 100.0 * share, 100.0 * CPU_SHARE_MAX,
        "met" if share <= CPU_SHARE_MAX else "SHORT"))
    print("  %-46s %8s  (target none)  %s" % ("soft-float / double helpers in the tick",
                                               len(bad), "met" if not bad else "SHORT"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
