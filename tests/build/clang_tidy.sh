#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# clang_tidy.sh <source-dir> <build-tree> [<dir>...]
#
# clang-tidy, with the check set of the repository's .clang-tidy (bugprone-*,
# clang-analyzer-*, cert-*, three documented exclusions; every finding an
# error), on every C file under the given directories (default: firmware
# hal) that the build tree compiles, with that tree's flags
# (compile_commands.json).  The file list comes from the database, so code
# other branches add to these directories is checked as soon as the host
# tree builds it; a file only another tree compiles (a board's startup code)
# is listed as not checked.  A reviewed false positive is silenced at its
# line with NOLINT(<check>) and a reason.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
# shellcheck source-path=SCRIPTDIR source=lib.sh
. "$here/lib.sh"

[ $# -ge 2 ] || fja_fail "usage: $0 <source-dir> <build-tree> [<dir>...]"
src=$1
tree=$2
shift 2
dirs=("$@")
[ ${#dirs[@]} -gt 0 ] || dirs=(firmware hal)

fja_need clang-tidy clang-tidy
fja_need python3 python3
db="$tree/compile_commands.json"
[ -f "$db" ] || fja_fail "no $db: configure the host tree first"

mapfile -t files < <(python3 - "$db" "$src" "${dirs[@]}" <<'PY'
import json, os, sys
db, src, dirs = sys.argv[1], os.path.realpath(sys.argv[2]), sys.argv[3:]
roots = [os.path.join(src, d) + os.sep for d in dirs]
seen = sorted({os.path.realpath(e["file"]) for e in json.load(open(db))})
for f in seen:
    if f.endswith(".c") and any(f.startswith(r) for r in roots):
        print(f)
PY
)
[ ${#files[@]} -gt 0 ] || fja_fail "no C file of ${dirs[*]} in $db"
for d in "${dirs[@]}"; do
    while IFS= read -r f; do
        printf '%s\n' "${files[@]}" | grep -xF "$(realpath "$f")" >/dev/null ||
            echo "not checked (no host compile command): ${f#"$src"/}"
    done < <(find "$src/$d" -name '*.c' 2>/dev/null)
done
clang-tidy --version | head -n 2
# The host tree's gcc-only flags (link-time optimisation) are not errors here.
fja_step "clang-tidy on ${#files[@]} files of ${dirs[*]}" clang-tidy -p "$tree" --quiet \
    --extra-arg=-Wno-ignored-optimization-argument --extra-arg=-Wno-unknown-warning-option \
    "${files[@]}"
echo "PASS: no clang-tidy finding in ${dirs[*]}"
