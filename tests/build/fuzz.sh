#!/usr/bin/env bash
# fuzz.sh <cmake> <generator> <source-dir> <build-tree> <runs> [<seconds>]
#
# Configures a fresh clang tree with FJA_FUZZ=ON (libFuzzer + ASan + UBSan),
# builds the fuzz targets of tests/fuzz, and runs each for <runs> executions
# (-runs; 0 with <seconds>: for that long) from a copy of its checked-in
# corpus tests/fuzz/corpus/<target>.  A finding (crash, sanitizer report,
# broken invariant, leak, timeout) fails the run; the reproducer is left in
# <build-tree>/artifacts.  Prints "FUZZ <target> <executions> execs <seconds> s"
# per target.  FJA_FUZZ_TIMEOUT_S (default 10) is libFuzzer's per-input
# wall-clock limit.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
# shellcheck source-path=SCRIPTDIR source=lib.sh
. "$here/lib.sh"

[ $# -ge 5 ] || fja_fail "usage: $0 <cmake> <generator> <source-dir> <build-tree> <runs> [<seconds>]"
cmake=$1
generator=$2
src=$3
tree=$4
runs=$5
seconds=${6:-0}

fja_need clang clang
fja_need pkg-config pkg-config

rm -rf "$tree"
fja_step "configure the fuzz build" "$cmake" -G "$generator" -S "$src" -B "$tree" \
    -DCMAKE_C_COMPILER=clang -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DFJA_FUZZ=ON -DFJA_BUILD_CHECKS=OFF
targets=(can_app params sim_params)
fja_step "build the fuzz targets" "$cmake" --build "$tree" --parallel "$(fja_jobs)" \
    --target "${targets[@]/#/fuzz_}"

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:halt_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
mkdir -p "$tree/artifacts"
for t in "${targets[@]}"; do
    work="$tree/corpus/$t"
    rm -rf "$work"
    mkdir -p "$work"
    cp "$src/tests/fuzz/corpus/$t/"* "$work/"
    log="$tree/fuzz_$t.log"
    limit=(-runs="$runs")
    if [ "$seconds" != 0 ]; then
        limit=(-max_total_time="$seconds")
    fi
    start=$(date +%s.%N)
    if ! "$tree/tests/fuzz/fuzz_$t" "${limit[@]}" -print_final_stats=1 -timeout="${FJA_FUZZ_TIMEOUT_S:-10}" \
        -rss_limit_mb=1024 -artifact_prefix="$tree/artifacts/$t-" "$work" >"$log" 2>&1; then
        tail -n 40 "$log" >&2
        fja_fail "fuzz_$t found a problem (reproducer in $tree/artifacts, log $log)"
    fi
    end=$(date +%s.%N)
    execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)
    printf "FUZZ %-10s %s execs %s s\n" "$t" "${execs:-?}" "$(awk -v a="$start" -v b="$end" "BEGIN { printf \"%.1f\", b - a }")"
done
echo "PASS: no finding"
