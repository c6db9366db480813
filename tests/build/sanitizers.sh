#!/usr/bin/env bash
# sanitizers.sh <cmake> <ctest> <generator> <c-compiler> <source-dir> <build-tree>
#
# Configures and builds a fresh host tree with AddressSanitizer and
# UndefinedBehaviorSanitizer (FJA_SANITIZE=ON, as the `asan` preset) and runs
# its unit and integration tests.  Any sanitizer report aborts the test
# program (-fno-sanitize-recover=all, halt_on_error), so it fails the run.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
# shellcheck source-path=SCRIPTDIR source=lib.sh
. "$here/lib.sh"

[ $# -eq 6 ] || fja_fail "usage: $0 <cmake> <ctest> <generator> <c-compiler> <source-dir> <build-tree>"
cmake=$1
ctest=$2
generator=$3
cc=$4
src=$5
tree=$6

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

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:halt_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}

rm -rf "$tree"
fja_step "configure the sanitizer build" "$cmake" -G "$generator" -S "$src" -B "$tree" \
    -DCMAKE_C_COMPILER="$cc" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DFJA_SANITIZE=ON -DFJA_BUILD_CHECKS=OFF
grep -q -- '-fsanitize=address,undefined' "$tree/compile_commands.json" ||
    fja_fail "the sanitizer flags did not reach the compiler"
fja_step "build the sanitizer build" "$cmake" --build "$tree" --parallel "$(fja_jobs)"
# Labels are regular expressions; build is excluded so these checks never recurse.
fja_step "unit and integration tests under ASan+UBSan" "$ctest" --test-dir "$tree" \
    -L 'unit|integration' -LE '^build$' --no-tests=error --output-on-failure \
    --parallel "$(fja_jobs)"
echo "PASS: unit and integration tests are clean under ASan+UBSan"
