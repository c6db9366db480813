#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# cppcheck.sh <source-dir> <work-dir>
#
# Static analysis of the code that runs on, or stands in for, the target:
# firmware/ and hal/.  Every directory of headers in firmware/, hal/ and
# host_sim/ is on the include path so that the types are known.  Findings of
# severity warning, performance or portability fail the test; a reviewed
# false positive is silenced at its line with `// cppcheck-suppress <id>`.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
# shellcheck source-path=SCRIPTDIR source=lib.sh
. "$here/lib.sh"

[ $# -eq 2 ] || fja_fail "usage: $0 <source-dir> <work-dir>"
src=$1
work=$2

fja_need cppcheck cppcheck

includes=()
while IFS= read -r dir; do
    includes+=("-I$dir")
done < <(find "$src/firmware" "$src/hal" "$src/host_sim" -name '*.h' -printf '%h\n' 2>/dev/null | sort -u)

mkdir -p "$work"
cppcheck --version
fja_step "cppcheck firmware/ hal/" cppcheck \
    --enable=warning,performance,portability --error-exitcode=1 --inline-suppr \
    --language=c --std=c11 --quiet -j "$(fja_jobs)" \
    --cppcheck-build-dir="$work" --suppress=missingIncludeSystem \
    "${includes[@]}" "$src/firmware" "$src/hal"
echo "PASS: cppcheck found nothing in firmware/ and hal/"
