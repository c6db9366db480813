#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# tools/format.sh [FILE...]: format the C and C++ sources in place with the
# clang-format of tools/setup.sh (version 14) and .clang-format.  Without
# arguments: every file that build.format checks (firmware/, hal/,
# host_sim/, tools/, tests/).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
# shellcheck source-path=SCRIPTDIR source=../tests/build/lib.sh
. "$root/tests/build/lib.sh"

cf=$(fja_clang_format)
if [ $# -gt 0 ]; then
    "$cf" -i --style=file "$@"
    exit 0
fi
mapfile -t files < <(fja_format_files "$root")
(cd "$root" && "$cf" -i --style=file "${files[@]}")
echo "formatted ${#files[@]} files"
