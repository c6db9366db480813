#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# tools/setup.sh: the first command of the quick start.
#
#   tools/setup.sh              install the Debian packages, build the host
#                               tree (preset `host`) and run the simulator
#   tools/setup.sh --deps-only  install the Debian packages only (used by CI)
#
# Debian 12 / Ubuntu: uses apt-get, through sudo unless run as root.  When every
# package is already installed it does not touch apt at all.
set -euo pipefail

packages=(
    cmake                    # build system (3.25 or newer for the presets)
    ninja-build              # the presets' generator
    build-essential          # host gcc, with the ASan/UBSan runtimes
    pkg-config               # finds cmocka
    libcmocka-dev            # unit test framework
    gcc-arm-none-eabi        # target compiler (Cortex-M4F)
    binutils-arm-none-eabi   # arm-none-eabi-nm/size/readelf for the target library check
    libnewlib-arm-none-eabi  # target C library
    cppcheck                 # static analysis (build.cppcheck)
    clang                    # libFuzzer targets (build.fuzz, tools/bench/fuzz_long.sh)
    libclang-rt-14-dev       # libFuzzer and the sanitizer runtimes for clang
    clang-tidy               # static analysis (build.clang_tidy)
    clang-format-14          # the source format (build.format, tools/format.sh): version 14 only
    libeigen3-dev            # design and reference-data tool
    qemu-system-arm          # the STM32F405 image in emulation (ctest -L pil)
    python3                  # plotting
    python3-matplotlib
    libsocketcan-dev         # hal/socketcan: bus state and error counters over netlink
    can-utils                # candump in the qemu tests
    python3-can              # the qemu tests' STATUS decoder (tests/qemu/decode_status.py), python/fja
    python3-pytest           # python/tests (ctest python.unit)
    python3-numpy            # python/fja: capture to NumPy arrays (Recorder.to_numpy)
    iproute2                 # ip link set canX type can bitrate ... (busybox ip cannot)
    qemu-system-x86          # the qemu tests: Debian's kernel, emulated SJA1000 CAN (kvaser_pci)
    busybox-static           # the qemu tests' initramfs
    cpio                     # packs it
    kmod                     # depmod for the kernel's modules
)

usage() {
    sed -n '3,10s/^# \{0,1\}//p' "$0"
}

say() { printf '== setup: %s\n' "$*"; }
die() {
    printf 'setup: error: %s\n' "$*" >&2
    exit 1
}

deps_only=0
for arg in "$@"; do
    case $arg in
        --deps-only) deps_only=1 ;;
        -h | --help) usage; exit 0 ;;
        *) usage >&2; die "unknown argument '$arg'" ;;
    esac
done

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)

installed() {
    [ "$(dpkg-query -W -f='${Status}' "$1" 2>/dev/null || true)" = "install ok installed" ]
}

install_packages() {
    if ! command -v dpkg-query >/dev/null || ! command -v apt-get >/dev/null; then
        die "this script installs with apt-get (Debian 12 or Ubuntu); install by hand: ${packages[*]}"
    fi

    local missing=() p
    for p in "${packages[@]}"; do
        installed "$p" || missing+=("$p")
    done
    if [ "${#missing[@]}" -eq 0 ]; then
        say "all ${#packages[@]} Debian packages are installed"
        return
    fi

    local sudo=()
    if [ "$(id -u)" -ne 0 ]; then
        command -v sudo >/dev/null || die "not root and no sudo: as root run apt-get install ${missing[*]}"
        sudo=(sudo)
    fi
    say "installing: ${missing[*]}"
    "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update -q ||
        die "apt-get update failed"
    "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -q \
        --no-install-recommends "${missing[@]}" </dev/null ||
        die "apt-get install failed for: ${missing[*]}"

    for p in "${missing[@]}"; do
        installed "$p" || die "package $p is still not installed"
    done
    say "installed ${#missing[@]} package(s)"
}

check_tools() {
    local tool
    for tool in cmake ninja gcc pkg-config arm-none-eabi-gcc arm-none-eabi-nm cppcheck; do
        command -v "$tool" >/dev/null || die "'$tool' is not on PATH after installing the packages"
    done
    pkg-config --exists cmocka || die "pkg-config does not find cmocka (libcmocka-dev)"
    # The presets need cmake 3.25 (workflow presets, version 6).
    local v
    v=$(cmake --version | awk 'NR == 1 { print $3 }')
    printf '%s\n3.25.0\n' "$v" | sort -V -C -r 2>/dev/null ||
        die "cmake $v is too old: the presets need 3.25 or newer"
    # Debian's matplotlib is for /usr/bin/python3; another python3 first on
    # PATH (pyenv, venv) may not see it.
    if ! python3 -c 'import matplotlib' >/dev/null 2>&1; then
        say "note: '$(command -v python3)' cannot import matplotlib; the plot tools need" \
            "/usr/bin/python3 (or pip install matplotlib in that environment)"
    fi
}

install_packages
check_tools

if [ "$deps_only" -eq 1 ]; then
    say "dependencies ready"
    exit 0
fi

cd "$root"
say "configuring the host build (build/host)"
cmake --preset host
say "building"
cmake --build --preset host
sim=build/host/host_sim/fja_sim
[ -x "$sim" ] || die "$sim was not built"
say "running the simulator: $sim"
"$sim"
say "done. Next: cmake --workflow --preset test"
