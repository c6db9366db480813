# SPDX-License-Identifier: Apache-2.0
# shellcheck shell=bash
# Shared helpers for the build.* test scripts (sourced, not run).

fja_fail() {
    echo "FAIL: $*" >&2
    exit 1
}

# fja_need <program> <debian-package>: fail, naming the package, when missing.
fja_need() {
    command -v "$1" >/dev/null 2>&1 ||
        fja_fail "'$1' not found; install the Debian package '$2'" \
            "(sudo apt-get install $2, or run tools/setup.sh --deps-only)"
}

fja_jobs() {
    nproc 2>/dev/null || echo 2
}

# fja_step <description> <command...>: print the command, run it, fail with
# the description when it fails.
fja_step() {
    local what=$1
    shift
    echo "== $what: $*"
    "$@" || fja_fail "$what (exit $?)"
}

# The clang-format of tools/setup.sh (clang-format-14): other major versions
# format differently, so the check and the fixer use this one only.
FJA_CLANG_FORMAT_MAJOR=14

# fja_clang_format: print the path of clang-format-14, or fail naming the package.
fja_clang_format() {
    local c v
    for c in "clang-format-$FJA_CLANG_FORMAT_MAJOR" clang-format; do
        command -v "$c" >/dev/null 2>&1 || continue
        v=$("$c" --version | sed -n 's/.*clang-format version \([0-9]*\)\..*/\1/p')
        if [ "$v" = "$FJA_CLANG_FORMAT_MAJOR" ]; then
            command -v "$c"
            return 0
        fi
    done
    fja_fail "clang-format $FJA_CLANG_FORMAT_MAJOR not found; install the Debian package" \
        "'clang-format-$FJA_CLANG_FORMAT_MAJOR' (tools/setup.sh --deps-only)"
}

# fja_format_files <source-dir>: the C and C++ sources under .clang-format,
# one per line, relative to <source-dir>, sorted.  Nothing in these
# directories is generated or third-party.
fja_format_files() {
    (cd "$1" && find firmware hal host_sim tools tests -type f \
        \( -name '*.c' -o -name '*.h' -o -name '*.cpp' -o -name '*.hpp' \) | LC_ALL=C sort)
}
