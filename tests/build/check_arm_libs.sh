#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# check_arm_libs.sh <tool-prefix> <build-tree> <library>...
#
# Checks the target static libraries of a cross build (cmake/arm-none-eabi.cmake):
#   - lib<library>.a exists in <build-tree>, once;
#   - every object is Cortex-M4F code with the hard-float calling convention;
#   - no undefined reference to a double-precision soft-float helper
#     (__aeabi_d*, __aeabi_*2d), to a double-precision libm function (sin, sqrt,
#     ...: the float ones end in f), or to the heap (malloc, free, calloc, realloc);
#   - the firmware sources were compiled with -Werror -Wdouble-promotion;
# and prints the size of each library.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
# shellcheck source-path=SCRIPTDIR source=lib.sh
. "$here/lib.sh"

[ $# -ge 3 ] || fja_fail "usage: $0 <tool-prefix> <build-tree> <library>..."
prefix=$1
tree=$2
shift 2

for tool in ar nm size readelf; do
    fja_need "${prefix}${tool}" binutils-arm-none-eabi
done
[ -d "$tree" ] || fja_fail "build tree '$tree' does not exist"

# Undefined symbols that must not appear in firmware objects.
soft_double='^__aeabi_(d[a-z0-9_]*|[a-z0-9]+2d)$'
libm_double='^(sin|cos|tan|asin|acos|atan|atan2|sinh|cosh|tanh|asinh|acosh|atanh|exp|exp2|expm1|log|log2|log10|log1p|pow|sqrt|cbrt|hypot|fabs|floor|ceil|round|lround|llround|trunc|rint|lrint|nearbyint|fmod|remainder|fmin|fmax|fma|copysign|ldexp|frexp|modf|erf|erfc|tgamma|lgamma)$'
heap='^_?(malloc|free|calloc|realloc|aligned_alloc|posix_memalign|memalign|valloc|sbrk)(_r)?$'

status=0
for name in "$@"; do
    mapfile -t found < <(find "$tree" -name "lib${name}.a" -not -path '*/CMakeFiles/*')
    if [ "${#found[@]}" -ne 1 ]; then
        echo "FAIL: expected exactly one lib${name}.a under $tree, found ${#found[@]}" >&2
        status=1
        continue
    fi
    lib=${found[0]}
    echo "== ${lib#"$tree"/}"

    members=$("${prefix}ar" t "$lib" 2>/dev/null | grep -c '\.o' || true)
    [ "$members" -gt 0 ] || { echo "FAIL: $lib has no objects" >&2; status=1; continue; }

    attrs=$("${prefix}readelf" -A "$lib")
    for tag in 'Tag_CPU_name: "7E-M"' 'Tag_THUMB_ISA_use: Thumb-2' \
               'Tag_FP_arch: VFPv4-D16' 'Tag_ABI_VFP_args: VFP registers'; do
        n=$(grep -cF "$tag" <<<"$attrs" || true)
        if [ "$n" -ne "$members" ]; then
            echo "FAIL: $tag in $n of $members objects of $lib (wrong -mcpu/-mfpu/-mfloat-abi?)" >&2
            status=1
        fi
    done

    # nm -u prints "<object>:" headers and "U <symbol>" lines.
    undefined=$("${prefix}nm" -u "$lib" | awk '$1 == "U" { print $2 }' | sort -u)
    for check in "soft-float double helper:$soft_double" \
                 "double-precision libm function:$libm_double" \
                 "heap allocation:$heap"; do
        what=${check%%:*}
        regex=${check#*:}
        bad=$(grep -E "$regex" <<<"$undefined" || true)
        if [ -n "$bad" ]; then
            echo "FAIL: $lib references $what(s): $(tr '\n' ' ' <<<"$bad")" >&2
            echo "      (objects:" >&2
            "${prefix}nm" -u -A "$lib" | grep -wF -f <(printf '%s\n' "$bad") | sed 's/^/        /' >&2
            echo "      )" >&2
            status=1
        fi
    done
    defined=$("${prefix}nm" -g --defined-only "$lib" | awk 'NF == 3 { print $3 }' | sort -u)
    echo "external references: $(comm -23 <(echo "$undefined") <(echo "$defined") | tr '\n' ' ')"

    "${prefix}size" -t "$lib"
done

# The warnings are part of the check: every firmware translation unit of this
# tree must have been compiled with them (and with the target's float ABI).
db="$tree/compile_commands.json"
[ -f "$db" ] || fja_fail "$db missing (CMAKE_EXPORT_COMPILE_COMMANDS)"
commands=$(grep '"command":' "$db" | grep -E -- '-c [^ ]*/firmware/' || true)
[ -n "$commands" ] || { echo "FAIL: no firmware sources in $db" >&2; status=1; }
for flag in -Werror -Wdouble-promotion -Wconversion -mfloat-abi=hard -mfpu=fpv4-sp-d16; do
    missing=$(grep -v -e "$flag" <<<"$commands" | grep -oE -- '-c [^ "]*' | sed 's/^-c //' | tr '\n' ' ' || true)
    if [ -n "$missing" ]; then
        echo "FAIL: compiled without $flag: $missing" >&2
        status=1
    fi
done

[ "$status" -eq 0 ] || fja_fail "target library check"
echo "PASS: $* are hard-float Cortex-M4F code without double-precision or heap references"
