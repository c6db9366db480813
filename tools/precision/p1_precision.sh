#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# p1_precision.sh - is a P1 figure float32 arithmetic or something else?
#
# Builds fja_sim a second time with every float of the project compiled as a
# double (all_double.h, forced in with -include; warnings off, see there),
# then runs P1 with the same options through the normal build and the
# all-double one, and prints the full row, both encoder floors and the
# controller's own part of each.  A figure that stays when everything is
# double is not float32 rounding.
#
# usage: tools/precision/p1_precision.sh [--host-build DIR] [--double-build DIR] [fja_sim options]
#   --host-build DIR    the normal build with fja_sim (default build/host; built if missing)
#   --double-build DIR  where the all-double build goes (default build/double)
#   the rest goes to fja_sim, e.g. --plant_joint_counts_per_rev 16777216
# exit status: 0 done, 1 a build or a run failed, 2 usage error
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
host="$root/build/host"
dbl="$root/build/double"
args=()
while [ $# -gt 0 ]; do
    case "$1" in
    -h | --help)
        sed -n '3,17p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'
        exit 0
        ;;
    --host-build | --double-build)
        [ $# -ge 2 ] || { echo "p1_precision.sh: $1 needs a directory" >&2; exit 2; }
        if [ "$1" = --host-build ]; then host="$2"; else dbl="$2"; fi
        shift 2
        ;;
    --protocol | --protocol=*)
        echo "p1_precision.sh: runs P1 only; --protocol is not an option here" >&2
        exit 2
        ;;
    *)
        args+=("$1")
        shift
        ;;
    esac
done

build() { # dir, extra configure arguments...
    local dir="$1"
    shift
    if [ ! -f "$dir/build.ninja" ] && [ ! -f "$dir/Makefile" ]; then
        local gen=()
        if command -v ninja >/dev/null; then gen=(-G Ninja); fi
        cmake -S "$root" -B "$dir" "${gen[@]}" -DCMAKE_BUILD_TYPE=RelWithDebInfo "$@" >/dev/null ||
            { echo "p1_precision.sh: configure of $dir failed" >&2; exit 1; }
    fi
    nice -n 10 cmake --build "$dir" --target fja_sim >/dev/null ||
        { echo "p1_precision.sh: build of fja_sim in $dir failed" >&2; exit 1; }
}

build "$host"
build "$dbl" "-DCMAKE_C_FLAGS=-include $here/all_double.h -w" -DFJA_BUILD_CHECKS=OFF

for b in "$host" "$dbl"; do
    if [ "$b" = "$host" ]; then what="float32 (the firmware as built)"; else what="all double"; fi
    echo "== $what: $b"
    out="$("$b/host_sim/fja_sim" --protocol P1 ${args[@]+"${args[@]}"})" ||
        { echo "p1_precision.sh: fja_sim failed in $b" >&2; exit 1; }
    printf '%s\n' "$out" | sed -n '3p;6,7p;9,10p' | sed 's/ *|.*$//'
done
