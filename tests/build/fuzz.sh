#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# fuzz.sh <cmake> <source-dir> <work-dir> <runs> [<seconds> [<compiler-launcher>]]
#
# Configures and builds the `fuzz` preset (clang, FJA_FUZZ=ON: libFuzzer +
# ASan + UBSan) in its tree build/fuzz of the source directory, incrementally:
#   cmake --preset fuzz; cmake --build --preset fuzz
# then runs each fuzz target of tests/fuzz for <runs> executions (-runs; 0
# with <seconds>: for that long) from a copy of its checked-in corpus
# tests/fuzz/corpus/<target> in <work-dir>/corpus.  A finding (crash,
# sanitizer report, broken invariant, leak, timeout) fails the run; the
# reproducer is left in <work-dir>/artifacts.  Prints "FUZZ <target>
# <executions> execs <seconds> s" per target.  FJA_FUZZ_TIMEOUT_S (default
# 10) is libFuzzer's per-input wall-clock limit.  <compiler-launcher>
# (ccache, when the calling tree uses it) is passed on to the fuzz tree.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
# shellcheck source-path=SCRIPTDIR source=lib.sh
. "$here/lib.sh"

if [ $# -lt 4 ] || [ $# -gt 6 ]; then
    fja_fail "usage: $0 <cmake> <source-dir> <work-dir> <runs> [<seconds> [<compiler-launcher>]]"
fi
cmake=$1
src=$2
work_dir=$3
runs=$4
seconds=${5:-0}
launcher=${6:-}
tree=$src/build/fuzz # the fuzz preset's binaryDir

fja_need clang clang
fja_need pkg-config pkg-config

cd "$src"
extra=()
if [ -n "$launcher" ]; then
    extra+=(-DCMAKE_C_COMPILER_LAUNCHER="$launcher" -DCMAKE_CXX_COMPILER_LAUNCHER="$launcher")
fi
fja_step "configure the fuzz tree" "$cmake" --preset fuzz "${extra[@]}"
[ -f "$tree/CMakeCache.txt" ] || fja_fail "the fuzz preset did not configure $tree"
targets=(can_app params sim_params) # the fuzz build preset's targets
fja_step "build the fuzz targets" "$cmake" --build --preset fuzz --parallel "$(fja_jobs)"

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:halt_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
mkdir -p "$work_dir/artifacts"
for t in "${targets[@]}"; do
    work="$work_dir/corpus/$t"
    rm -rf "$work"
    mkdir -p "$work"
    cp "$src/tests/fuzz/corpus/$t/"* "$work/"
    log="$work_dir/fuzz_$t.log"
    limit=(-runs="$runs")
    if [ "$seconds" != 0 ]; then
        limit=(-max_total_time="$seconds")
    fi
    start=$(date +%s.%N)
    if ! "$tree/tests/fuzz/fuzz_$t" "${limit[@]}" -print_final_stats=1 -timeout="${FJA_FUZZ_TIMEOUT_S:-10}" \
        -rss_limit_mb=1024 -artifact_prefix="$work_dir/artifacts/$t-" "$work" >"$log" 2>&1; then
        tail -n 40 "$log" >&2
        fja_fail "fuzz_$t found a problem (reproducer in $work_dir/artifacts, log $log)"
    fi
    end=$(date +%s.%N)
    execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)
    printf "FUZZ %-10s %s execs %s s\n" "$t" "${execs:-?}" "$(awk -v a="$start" -v b="$end" "BEGIN { printf \"%.1f\", b - a }")"
done
echo "PASS: no finding"
