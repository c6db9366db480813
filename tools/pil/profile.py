#!/usr/bin/env python3
"""profile.py - instructions per function of the cost image's run (a developer tool).

    profile.py --image build/stm32f405/firmware/board/stm32f405/fja_stm32f405_prof.elf \
        [--ticks 50] [--top 40] [--qemu qemu-system-arm]

Runs the image under QEMU with one instruction per translation block
(-singlestep) and logs every executed block (-d exec,nochain), so each log
line is one guest instruction, named by QEMU after the ELF symbol that holds
it.  Prints, per function, the instructions executed (exclusive of callees)
and that count per application step: the cost image runs each of its five
scenarios twice (one pass times the application step, one the controller
step), ticks + 1 steps each, so a function of the step is divided by
2 * 5 * (ticks + 1).  Functions of the harness (main_cost.c: the synthetic
motion, fja_can_encode_cmd, fja_hal_pil_load, the statistics) appear in the
list too; they are not part of the step.

With --within fja_app_step only the instructions from an entry of that
function until control is back in its caller are counted (the step and its
callees, without the harness), and "per step" divides by its calls.
--by-file and --lines F sum the counts by source file or by source line of F
(addr2line: inlined code counts where it was written), --annotate F prints
F's disassembly with the executions of each instruction, and --callers F
who calls F.

fja_stm32f405_prof is main_cost.c built with FJA_COST_TICKS=50, so the trace
stays about a million lines (10 to 20 s).
"""
import argparse
import collections
import os
import subprocess
import sys
import tempfile

SCENARIOS = 5
PASSES = 2


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--image", required=True)
    ap.add_argument("--qemu", default="qemu-system-arm")
    ap.add_argument("--ticks", type=int, default=50, help="FJA_COST_TICKS of the image")
    ap.add_argument("--top", type=int, default=40)
    ap.add_argument("--nm", default="arm-none-eabi-nm")
    ap.add_argument("--callers", action="append", default=[],
                    help="also list who calls this function, and how often (repeatable)")
    ap.add_argument("--objdump", default="arm-none-eabi-objdump")
    ap.add_argument("--addr2line", default="arm-none-eabi-addr2line")
    ap.add_argument("--lines", action="append", default=[],
                    help="sum this function's instructions by source line (inlined code "
                         "counts at its own line; repeatable)")
    ap.add_argument("--within", help="count only instructions from an entry of this function "
                    "until control is back in its caller (its callees included)")
    ap.add_argument("--by-file", action="store_true",
                    help="sum every instruction by the source file it was written in (inlined "
                         "code counts in its own file)")
    ap.add_argument("--annotate", action="append", default=[],
                    help="print this function's disassembly with executions per step (repeatable)")
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        fifo = os.path.join(tmp, "trace")
        os.mkfifo(fifo)
        cmd = [a.qemu, "-M", "netduinoplus2", "-display", "none", "-monitor", "none",
               "-icount", "shift=0,align=off,sleep=off", "-serial", "file:" + os.path.join(tmp, "out"),
               "-semihosting-config", "enable=on,target=native", "-singlestep",
               "-d", "exec,nochain", "-D", fifo, "-kernel", a.image]
        print("$ " + " ".join(cmd))
        q = subprocess.Popen(cmd)
        count = collections.Counter()
        entries = {}  # entry address of each function asked about
        if a.callers or a.within:
            nm = subprocess.run([a.nm, a.image], capture_output=True, text=True, check=True)
            for l in nm.stdout.splitlines():
                f3 = l.split()
                if len(f3) == 3 and (f3[2] in a.callers or f3[2] == a.within):
                    entries[int(f3[0], 16) & ~1] = f3[2]
        callers = collections.defaultdict(collections.Counter)
        prev = ""
        inside, caller, calls_within = not a.within, None, 0
        pcs = collections.Counter()
        owner = {}
        want_pc = bool(a.annotate or a.lines or a.by_file)
        with open(fifo, "r", errors="replace") as f:
            for line in f:
                if not line.startswith("Trace "):
                    continue
                name = line.rstrip("\n").rsplit("] ", 1)[-1]
                if a.within:
                    if not inside:
                        if name == a.within and \
                                int(line.split("[", 1)[1].split("/")[1], 16) in entries:
                            inside, caller = True, prev
                            calls_within += 1
                        else:
                            prev = name
                            continue
                    elif name == caller:
                        inside = False
                        prev = name
                        continue
                count[name] += 1
                if entries or want_pc:
                    pc = int(line.split("[", 1)[1].split("/")[1], 16)
                    if want_pc and (a.by_file or name in a.annotate or name in a.lines):
                        pcs[pc] += 1
                        owner[pc] = name
                    if pc in entries:
                        callers[entries[pc]][prev] += 1
                prev = name
        rc = q.wait(timeout=60)
        with open(os.path.join(tmp, "out")) as f:
            out = f.read()
    if rc != 0 or "fja_cost: end" not in out:
        sys.stderr.write(out)
        raise SystemExit("profile: the image did not run to its end")
    steps = SCENARIOS * PASSES * (a.ticks + 1)
    if a.within:
        steps = calls_within
        print("\n%d calls of %s; counted within them only" % (calls_within, a.within))
    total = sum(count.values())
    print("\n%d instructions in all; per step = count / %d" % (total, steps))
    print("%-40s %12s %10s" % ("function", "instructions", "per step"))
    for name, n in count.most_common(a.top):
        print("%-40s %12d %10.1f" % (name, n, n / steps))
    if a.by_file:
        allpc = sorted(pcs)
        where = subprocess.run([a.addr2line, "-e", a.image] + ["%x" % pc for pc in allpc],
                               capture_output=True, text=True, check=True).stdout.split("\n")
        by_file = collections.Counter()
        for pc, loc in zip(allpc, where):
            by_file[loc.rsplit("/", 1)[-1].split(":")[0]] += pcs[pc]
        print("\ninstructions per step, by source file")
        for f, n in by_file.most_common():
            print("  %-40s %10.1f" % (f, n / steps))
    for fn in a.lines:
        mine = sorted(pc for pc in pcs if pc in owner and owner[pc] == fn)
        where = subprocess.run([a.addr2line, "-e", a.image] + ["%x" % pc for pc in mine],
                               capture_output=True, text=True, check=True).stdout.split("\n")
        by_line = collections.Counter()
        for pc, loc in zip(mine, where):
            by_line[loc.rsplit("/", 1)[-1].split(" ")[0]] += pcs[pc]
        print("\n%s: instructions per step, by source line" % fn)
        for loc, n in by_line.most_common(a.top):
            print("  %-40s %10.1f" % (loc, n / steps))
    for fn in a.annotate:
        dis = subprocess.run([a.objdump, "-d", "--no-show-raw-insn", "--disassemble=" + fn,
                              a.image], capture_output=True, text=True, check=True).stdout
        print("\n%s: executions per step, by instruction" % fn)
        for l in dis.splitlines():
            head = l.split(":", 1)[0].strip()
            try:
                pc = int(head, 16)
            except ValueError:
                continue
            if ":" in l and l.startswith(" "):
                print("%8.2f %s" % (pcs.get(pc, 0) / steps, l.rstrip()))
    for fn in a.callers:
        print("\ncalls of %s, by caller (per step):" % fn)
        for name, n in callers[fn].most_common():
            print("  %-38s %12d %10.2f" % (name, n, n / steps))


if __name__ == "__main__":
    main()
