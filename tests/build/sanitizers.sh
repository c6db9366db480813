#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# sanitizers.sh <cmake> <ctest> <c-compiler> <source-dir> [<compiler-launcher>]
#
# The `asan` presets of CMakePresets.json, run as a developer runs them
# (cmake --workflow --preset asan does the same three steps):
#   cmake --preset asan; cmake --build --preset asan; ctest --preset asan
# so this test and the developer share one sanitizer tree, build/asan of the
# source directory, built incrementally.  FJA_SANITIZE=ON builds every target
# with AddressSanitizer and UndefinedBehaviorSanitizer; the test preset runs
# the unit and integration tests with its ASAN_OPTIONS and UBSAN_OPTIONS.
# Any sanitizer report aborts the test program (-fno-sanitize-recover=all,
# halt_on_error), so it fails the run.  <compiler-launcher> (ccache, when the
# calling tree uses it) is passed on to the sanitizer tree.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
# shellcheck source-path=SCRIPTDIR source=lib.sh
. "$here/lib.sh"

if [ $# -lt 4 ] || [ $# -gt 5 ]; then
    fja_fail "usage: $0 <cmake> <ctest> <c-compiler> <source-dir> [<compiler-launcher>]"
fi
cmake=$1
ctest=$2
cc=$3
src=$4
launcher=${5:-}
tree=$src/build/asan # the asan preset's binaryDir

fja_need pkg-config pkg-config

# The sanitizer runtimes come with gcc (libasan, libubsan): make sure they link.
probe=$(mktemp -d)
trap 'rm -rf "$probe"' EXIT
echo 'int main(void) { return 0; }' >"$probe/probe.c"
if ! { "$cc" -fsanitize=address,undefined "$probe/probe.c" -o "$probe/probe" >/dev/null 2>&1 &&
    "$probe/probe"; }; then
    fja_fail "'$cc -fsanitize=address,undefined' does not build or run;" \
        "install the Debian package 'build-essential' (gcc with libasan and libubsan)"
fi

cd "$src"
extra=(-DCMAKE_C_COMPILER="$cc")
if [ -n "$launcher" ]; then
    extra+=(-DCMAKE_C_COMPILER_LAUNCHER="$launcher" -DCMAKE_CXX_COMPILER_LAUNCHER="$launcher")
fi
fja_step "configure the sanitizer tree" "$cmake" --preset asan "${extra[@]}"
[ -f "$tree/CMakeCache.txt" ] || fja_fail "the asan preset did not configure $tree"
grep -q -- '-fsanitize=address,undefined' "$tree/compile_commands.json" ||
    fja_fail "the sanitizer flags did not reach the compiler"
fja_step "build the sanitizer tree" "$cmake" --build --preset asan --parallel "$(fja_jobs)"
fja_step "unit and integration tests under ASan+UBSan" "$ctest" --preset asan \
    --parallel "$(fja_jobs)"
echo "PASS: unit and integration tests are clean under ASan+UBSan"
