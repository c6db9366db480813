#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# fuzz_long.sh [<runs> [<seconds>]] - the fuzz targets run long (a benchmark,
# not a test): builds the clang fuzz tree (preset `fuzz`, build/fuzz, the one
# build.fuzz uses) and runs each target for <runs> executions (default 10^7),
# or for <seconds> each when given, from a copy of its checked-in corpus in
# build/fuzz-long.  Prints executions and time
# per target; a finding stops it with the reproducer in
# build/fuzz-long/artifacts.  CI runs the same targets short (build.fuzz).
set -euo pipefail
src=$(cd "$(dirname "$0")/../.." && pwd)
runs=${1:-10000000}
seconds=${2:-0}
# Long runs share the machine: a 10 s wall-clock limit per input reported a
# descheduled process as a timeout (a 0.05 s input), so the limit is 60 s here.
export FJA_FUZZ_TIMEOUT_S=${FJA_FUZZ_TIMEOUT_S:-60}
exec nice -n 10 bash "$src/tests/build/fuzz.sh" cmake "$src" "$src/build/fuzz-long" \
    "$runs" "$seconds"
