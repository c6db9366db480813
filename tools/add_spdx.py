#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""add_spdx.py [FILE...]: put the SPDX line on the project's source files that lack it.

Without arguments, every file tests/build/check_spdx.sh checks.  The line goes
first, in the file's own comment syntax (after a #! line and, in C, as a line
comment before the file's opening block comment).
"""
import subprocess
import sys

TAG = "SPDX-License-Identifier: Apache-2.0"
PATTERNS = ["*.c", "*.h", "*.cpp", "*.hpp", "*.py", "*.sh", "*.cmake", "CMakeLists.txt", "*.ld",
            ".ci/run"]


def comment(path):
    if path.endswith((".c", ".h", ".cpp", ".hpp", ".ld")):
        return "/* %s */\n" % TAG if path.endswith(".ld") else "// %s\n" % TAG
    return "# %s\n" % TAG


def main(argv):
    files = argv[1:] or subprocess.run(["git", "ls-files", "--"] + PATTERNS, check=True,
                                       capture_output=True, text=True).stdout.split()
    changed = 0
    for f in files:
        with open(f, encoding="utf-8") as fh:
            lines = fh.readlines()
        if any(TAG in l for l in lines[:5]):
            continue
        at = 1 if lines and lines[0].startswith("#!") else 0
        lines.insert(at, comment(f))
        with open(f, "w", encoding="utf-8") as fh:
            fh.writelines(lines)
        changed += 1
    print("add_spdx: %d of %d files given the SPDX line" % (changed, len(files)))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
