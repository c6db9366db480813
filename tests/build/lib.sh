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
