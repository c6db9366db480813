#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# check_format.sh <source-dir>
#
# Every C and C++ source of firmware/, hal/, host_sim/, tools/ and tests/ is
# formatted as .clang-format says (clang-format 14 --dry-run -Werror).  Prints
# each violation, then "FORMAT <files checked> files, <files> misformatted,
# <warnings> warnings"; fails when there is any.  tools/format.sh fixes them.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
# shellcheck source-path=SCRIPTDIR source=lib.sh
. "$here/lib.sh"

[ $# -eq 1 ] || fja_fail "usage: $0 <source-dir>"
src=$1
[ -f "$src/.clang-format" ] || fja_fail "no .clang-format in $src"
cf=$(fja_clang_format)
echo "== $("$cf" --version)"

mapfile -t files < <(fja_format_files "$src")
[ "${#files[@]}" -gt 0 ] || fja_fail "no C or C++ sources found under $src"

log=$(mktemp)
trap 'rm -f "$log" "$log.v"' EXIT
rc=0
(cd "$src" && "$cf" --dry-run -Werror --style=file "${files[@]}") >"$log" 2>&1 || rc=$?
grep -- '-Wclang-format-violations' "$log" >"$log.v" || true
warnings=$(wc -l <"$log.v")
bad=$(cut -d: -f1 "$log.v" | sort -u | wc -l)
cat "$log.v"
echo "FORMAT ${#files[@]} files, $bad misformatted, $warnings warnings"
if [ "$rc" -ne 0 ] && [ "$warnings" -eq 0 ]; then
    cat "$log" >&2
    fja_fail "clang-format failed (exit $rc)"
fi
[ "$warnings" -eq 0 ] || fja_fail "$bad of ${#files[@]} files are not formatted; run tools/format.sh"
echo "PASS: every source is formatted"
