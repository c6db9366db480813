# SPDX-License-Identifier: Apache-2.0
"""One name per parameter: what each tool writes uses the parameter table's
names (firmware/app/fja_params_table.h, read by fja.params), and loads into a
node (fja_node --params) and into the simulator (fja_sim --params) as it is,
with no old-name warning.

  fja_ident_fit --out    an identification result (of fja_ident_run's log)
  fja_sim --cal-out      the firmware's joint-encoder calibration (protocol CAL)
  fja_sim --dump-params  every simulator key: a firmware parameter by its
                         table name, else a simulator key (no dot, and not an
                         old spelling of a table name)

fja_node is given no interface (fja_no_such_if0): it applies and checks
every --params file before it opens one, so a file it takes ends in exit 3
(no such interface) after "N parameter(s) applied", and one it refuses in
exit 1 before.  `fja_can params load` on a running node is qemu.python_host's.

usage: param_names.py FJA_SIM FJA_NODE FJA_IDENT_RUN FJA_IDENT_FIT REPO
"""
import os
import re
import struct
import subprocess
import sys
import tempfile

SIM, NODE, IDENT_RUN, IDENT_FIT, REPO = sys.argv[1:6]
sys.path.insert(0, os.path.join(REPO, "python"))
from fja import params as P  # noqa: E402  (the table, parsed from the C header)

CLASSES = ("grounded", "ankle", "knee", "hip")
failures = []


def check(cond, what):
    print(("ok: " if cond else "FAIL: ") + what)
    if not cond:
        failures.append(what)


def run(*args):
    r = subprocess.run(list(args), capture_output=True, text=True, timeout=120)
    return r.returncode, r.stdout, r.stderr


def assignments(text):
    """[(name, value)] of the `name = value` lines (comments dropped)."""
    out = []
    for line in text.splitlines():
        line = line.split("#", 1)[0].strip()
        if line:
            name, value = (s.strip() for s in line.split("=", 1))
            out.append((name, value))
    return out


def f32(v):
    return struct.pack("<f", float(v))


def table_names_only(path, what):
    pairs = assignments(open(path).read())
    unknown = [n for n, _ in pairs if n not in P._BY_NAME]
    check(pairs and not unknown, f"{what}: {len(pairs)} names, all the table's {unknown or ''}")
    return pairs


def loads_into_node(path, n, what):
    rc, out, err = run(NODE, "--iface", "fja_no_such_if0", "--joint", "1", "--params", path)
    check(rc == 3 and f"joint 1: {n} parameter(s) applied from {path}" in out
          and "old name" not in err, f"{what}: fja_node --params applies {n}, no warning "
          f"(exit {rc}: {out.strip()} {err.strip()})")


def loads_into_sim(path, pairs, what):
    rc, out, err = run(SIM, "--params", path, "--dump-params")
    dumped = dict(assignments(out))
    same = all(n in dumped and f32(dumped[n]) == f32(v) for n, v in pairs)
    check(rc == 0 and err == "" and same,
          f"{what}: fja_sim --params takes every value (float32 for float32), no warning "
          f"(exit {rc}{': ' + err.strip() if err else ''})")


with tempfile.TemporaryDirectory() as tmp:
    log, ident = os.path.join(tmp, "ident.csv"), os.path.join(tmp, "ident.params")
    rc, _, err = run(IDENT_RUN, "--out", log, "--duration", "4")
    check(rc == 0, f"fja_ident_run (exit {rc} {err.strip()})")
    rc, _, err = run(IDENT_FIT, log, "--out", ident)
    check(rc == 0, f"fja_ident_fit --out (exit {rc} {err.strip()})")
    pairs = table_names_only(ident, "fja_ident_fit --out")
    check({n for n, _ in pairs} == {"ctrl.design.inertia_kgm2", "ctrl.design.damping_nms_rad",
                                    "ctrl.design.stiffness_nm_rad", "ctrl.design.current_tau_s"},
          "fja_ident_fit --out: the four design inputs")
    loads_into_node(ident, len(pairs), "identification")
    loads_into_sim(ident, pairs, "identification")

    cal = os.path.join(tmp, "cal.params")
    rc, _, err = run(SIM, "--protocol", "CAL", "--cal-out", cal)
    check(rc == 0, f"fja_sim --protocol CAL --cal-out (exit {rc} {err.strip()})")
    pairs = table_names_only(cal, "fja_sim --cal-out")
    check(len(pairs) == 16 and all(n.startswith("joint_cal.") for n, _ in pairs),
          "fja_sim --cal-out: the 16 joint_cal coefficients")
    loads_into_node(cal, 16, "calibration")
    loads_into_sim(cal, pairs, "calibration")

    # both into two joints at once, one file each
    rc, out, _ = run(NODE, "--iface", "fja_no_such_if0", "--joint", "1", "--joint", "2",
                     "--params", ident, "--params", cal)
    check(rc == 3 and "joint 1: 4 parameter(s) applied" in out
          and "joint 2: 16 parameter(s) applied" in out, "fja_node: one --params per --joint")

    # refusals, before any interface is opened: a value out of its field's range, a
    # configuration the application refuses as a whole, a name that is no parameter
    for text, want in (("ctrl.current_max_a = -1\n", "ctrl.current_max_a = -1 refused"),
                       ("ctrl.design.q_hz = 499\n", "the configuration with its values is refused"),
                       ("plant_coulomb_nm = 0.1\n", "'plant_coulomb_nm' is not a parameter")):
        bad = os.path.join(tmp, "bad.params")
        with open(bad, "w") as f:
            f.write(text)
        rc, _, err = run(NODE, "--iface", "fja_no_such_if0", "--params", bad)
        check(rc == 1 and want in err, f"fja_node --params refuses {text.strip()!r}: {err.strip()}")

    # old names: loaded, warned, in both
    old = os.path.join(tmp, "old.params")
    with open(old, "w") as f:
        f.write(open(ident).read().replace("ctrl.design.", "ctrl_"))
    rc, out, err = run(NODE, "--iface", "fja_no_such_if0", "--params", old)
    check(rc == 3 and "ctrl_inertia_kgm2 is the old name of ctrl.design.inertia_kgm2" in err,
          "fja_node --params: an old name loads with a warning")
    rc, out, err = run(SIM, "--params", old, "--dump-params")
    check(rc == 0 and "ctrl_stiffness_nm_rad is the old name of ctrl.design.stiffness_nm_rad"
          in err, "fja_sim --params: an old name loads with a warning")
    rc, out, err = run(SIM, "--set", "ankle_ctrl_ph_taps=8", "--dump-params")
    check(rc == 0 and "ankle.ctrl.design.ph_taps = 8" in out and "old name" in err,
          "fja_sim --set: an old class key loads with a warning, dumped by its name")

    # the flash image: --flash, and --params given one is the deprecated spelling
    flash = os.path.join(tmp, "joint.flash")
    rc, out, _ = run(NODE, "--iface", "fja_no_such_if0", "--flash", flash)
    check(rc == 3 and os.path.getsize(flash) > 0 and "no valid record" in out,
          "fja_node --flash: a blank store created")
    rc, out, err = run(NODE, "--iface", "fja_no_such_if0", "--params", flash)
    check(rc == 3 and "deprecated" in err and "no valid record" in out,
          "fja_node --params FLASH: taken as --flash, with a warning")

# every key fja_sim writes: a table name, or a simulator key that is no old name
rc, out, err = run(SIM, "--set", "knee.ctrl.design.q_hz=20", "--set", "joint_cal.cos_counts[2]=0.5",
                   "--dump-params")
check(rc == 0 and err == "", "fja_sim --dump-params")
bad = []
for name, _ in assignments(out):
    base = name
    for c in CLASSES:
        if name.startswith(c + "."):
            base = name[len(c) + 1:]
    if base in P._BY_NAME:
        continue
    try:
        P.canonical_name(base)
        bad.append(f"{name} (an old name)")
    except KeyError:
        if "." in base or re.search(r"[^a-z0-9_]", base):
            bad.append(f"{name} (a dotted name the table does not know)")
check(not bad, f"fja_sim --dump-params: every key a table name or a simulator key {bad or ''}")
check("knee.ctrl.design.q_hz = 20" in out and "joint_cal.cos_counts[2] = 0.5" in out,
      "fja_sim --dump-params: class and calibration keys by their names")

sys.exit(1 if failures else 0)
