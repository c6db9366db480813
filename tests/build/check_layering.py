#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""check_layering.py - fail on an arrow that points up the layers.

    check_layering.py [--cmake=CMAKE] SOURCE_DIR [BUILD_DIR]

The project's modules and what each may use, lowest first (LAYERS below):

    firmware/common          result codes, constants
    firmware/control         the control core
    hal/include              the hardware contract
    hal/common, canopen      the frame ring; the CANopen master core
    host_sim/plant           the plant model
    hal/<backend>            one folder per backend: knows the contract, never
                             the application or the control core
    firmware/app             the application step
    firmware/board/stm32f405 the board: binds backends to the application
    host_sim                 the simulation runner
    tools, tests             host programs and tests (may use everything below)

Two graphs are read and every arrow in them is checked against that table:

  * the include graph: every `#include "..."` of every C/C++ source and
    header, resolved to the file it names (same folder first, then the one
    file of that name in the tree), gives an arrow from the includer's
    module to the included file's module;
  * the link graph (with BUILD_DIR): CMake's file API reply, which the top
    CMakeLists.txt requests at every configure, gives each target's sources
    (hence its module) and the targets it depends on.

It also checks that the firmware's pure modules include no header but the C
library's few freestanding ones, and that the table itself has no cycle.
Exit 0 when every arrow points down; 1 with one line per upward arrow.
"""
import json
import os
import re
import subprocess
import sys

# module -> the modules it may use (besides itself).  Order is lowest first.
LAYERS = {
    "firmware/common": set(),
    "firmware/control": {"firmware/common"},
    "hal/include": {"firmware/common"},
    "hal/common": {"hal/include", "firmware/common"},
    "firmware/canopen": {"hal/include", "firmware/common"},
    "host_sim/plant": {"firmware/common"},
    "hal/backend": {"hal/include", "hal/common", "firmware/canopen", "firmware/common"},
    "hal/sim": {"hal/include", "hal/common", "firmware/common", "host_sim/plant"},
    "firmware/app": {"firmware/control", "firmware/canopen", "hal/include", "firmware/common"},
    "firmware/board": {"firmware/app", "firmware/control", "firmware/canopen", "hal/include",
                       "hal/common", "hal/backend", "firmware/common"},
    "host_sim": {"host_sim/plant", "hal/sim", "hal/backend", "hal/common", "hal/include",
                 "firmware/app", "firmware/control", "firmware/canopen", "firmware/common"},
}
EVERYTHING_BELOW = set(LAYERS)
LAYERS["tools"] = EVERYTHING_BELOW | {"tools"}
LAYERS["tests"] = EVERYTHING_BELOW | {"tools", "tests"}

# Folders of hal/ that are backends (everything but the contract, the ring and
# the simulator backend, which has its own row).
HAL_SPECIAL = {"include", "common", "sim"}

# The pure modules: standard headers they may include.
PURE = {"firmware/common", "firmware/control", "firmware/canopen", "firmware/app", "hal/include",
        "hal/common"}
FREESTANDING = {"stdint.h", "stdbool.h", "stddef.h", "string.h", "math.h", "float.h",
                "limits.h"}

SOURCE_EXT = (".c", ".h", ".cpp", ".hpp")
SKIP_DIRS = {".git", "build", "corpus"}


def module_of(rel):
    """The module a file (path relative to the source dir) belongs to, or None."""
    parts = rel.replace(os.sep, "/").split("/")
    top = parts[0]
    if top in ("tools", "tests"):
        return top
    if top == "firmware" and len(parts) > 2:
        if parts[1] == "board":
            return "firmware/board"
        return "firmware/" + parts[1]
    if top == "hal" and len(parts) > 2:
        return "hal/" + parts[1] if parts[1] in HAL_SPECIAL else "hal/backend"
    if top == "host_sim":
        return "host_sim/plant" if len(parts) > 2 and parts[1] == "plant" else "host_sim"
    return None


def sources(root):
    for d, dirs, files in os.walk(root):
        dirs[:] = [x for x in dirs if x not in SKIP_DIRS and not x.startswith("build")]
        for f in files:
            if f.endswith(SOURCE_EXT):
                yield os.path.relpath(os.path.join(d, f), root)


INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^>"]+)[>"]', re.M)


def check_cycles(problems):
    state = {}

    def visit(m, path):
        if state.get(m) == "done":
            return
        if state.get(m) == "open":
            problems.append("the layer table has a cycle: " + " -> ".join(path + [m]))
            return
        state[m] = "open"
        for n in sorted(LAYERS[m] - {m}):
            visit(n, path + [m])
        state[m] = "done"

    for m in LAYERS:
        visit(m, [])


def check_includes(root, problems):
    files = sorted(sources(root))
    by_name = {}
    for f in files:
        by_name.setdefault(os.path.basename(f), []).append(f)
    arrows = 0
    for f in files:
        src = module_of(f)
        if src is None:
            continue
        with open(os.path.join(root, f), encoding="utf-8", errors="replace") as fh:
            text = fh.read()
        for m in INCLUDE.finditer(text):
            kind, name = m.group(1), m.group(2)
            line = text.count("\n", 0, m.start()) + 1
            if kind == "<":
                if src in PURE and name not in FREESTANDING:
                    problems.append("%s:%d: %s is pure C but includes <%s>" % (f, line, src, name))
                continue
            local = os.path.normpath(os.path.join(os.path.dirname(f), name))
            if os.path.exists(os.path.join(root, local)):
                target = local
            else:
                cands = by_name.get(os.path.basename(name), [])
                if len(cands) != 1:
                    continue  # a system or generated header, or ambiguous: not ours to judge
                target = cands[0]
            dst = module_of(target)
            if dst is None or dst == src:
                continue
            arrows += 1
            if dst not in LAYERS[src]:
                problems.append("%s:%d: %s includes %s (%s): an arrow up the layers"
                                % (f, line, src, target, dst))
    return arrows


def check_links(root, build, cmake, problems):
    reply = os.path.join(build, ".cmake", "api", "v1", "reply")
    if not os.path.isdir(reply) and cmake:
        # The first configure of a tree writes the query (CMakeLists.txt) but
        # answers it only from the next one on.
        subprocess.run([cmake, build], check=False, stdout=subprocess.DEVNULL)
    if not os.path.isdir(reply):
        problems.append("%s: no CMake file API reply (configure the tree again)" % reply)
        return 0
    index = sorted(f for f in os.listdir(reply) if f.startswith("index-"))[-1]
    with open(os.path.join(reply, index)) as fh:
        idx = json.load(fh)
    cm_file = idx["reply"]["codemodel-v2"]["jsonFile"]
    with open(os.path.join(reply, cm_file)) as fh:
        cm = json.load(fh)
    targets = {}
    for t in cm["configurations"][0]["targets"]:
        with open(os.path.join(reply, t["jsonFile"])) as fh:
            targets[t["id"]] = json.load(fh)
    root_abs = os.path.realpath(root)

    def module_of_target(t):
        mods = set()
        for s in t.get("sources", []):
            p = s["path"]
            p = os.path.relpath(os.path.realpath(os.path.join(root_abs, p)), root_abs)
            if p.startswith(".."):
                continue  # generated in the build tree
            m = module_of(p)
            if m is not None:
                mods.add(m)
        return mods

    arrows = 0
    for tid, t in targets.items():
        if t["type"] not in ("STATIC_LIBRARY", "EXECUTABLE", "SHARED_LIBRARY", "OBJECT_LIBRARY"):
            continue
        src_mods = module_of_target(t)
        if len(src_mods) > 1:
            # A host program may compile sources of the layers below it (the
            # PIL host, the fuzz targets): it belongs where it is defined.
            home = module_of(t["paths"]["source"] + "/CMakeLists.txt")
            if home not in ("tools", "tests"):
                problems.append("target %s mixes modules: %s"
                                % (t["name"], ", ".join(sorted(src_mods))))
            src_mods = {home} if home else src_mods
        for dep in t.get("dependencies", []):
            d = targets.get(dep["id"])
            if d is None:
                continue
            for sm in src_mods:
                for dm in module_of_target(d):
                    if dm == sm:
                        continue
                    arrows += 1
                    if dm not in LAYERS[sm]:
                        problems.append("target %s (%s) links %s (%s): an arrow up the layers"
                                        % (t["name"], sm, d["name"], dm))
    return arrows


def main(argv):
    cmake = None
    if len(argv) > 2 and argv[1].startswith("--cmake="):
        cmake = argv[1][len("--cmake="):]
        argv = argv[:1] + argv[2:]
    if len(argv) not in (2, 3):
        sys.stderr.write(__doc__)
        return 2
    root = argv[1]
    problems = []
    check_cycles(problems)
    n_inc = check_includes(root, problems)
    n_link = check_links(root, argv[2], cmake, problems) if len(argv) == 3 else 0
    for p in problems:
        print(p)
    print("layering: %d include arrows and %d link arrows between modules, %d upward"
          % (n_inc, n_link, len(problems)))
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
