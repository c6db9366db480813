#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# cross_arm.sh <cmake> <source-dir> [<compiler-launcher>]
#
# Configures and builds the `stm32f405` preset (cmake/arm-none-eabi.cmake):
#   cmake --preset stm32f405; cmake --build --preset stm32f405
# in its tree build/stm32f405 of the source directory, incrementally, the
# same tree a developer flashes from.  Then checks the target libraries with
# check_arm_libs.sh and that every STM32F405 image (board, PIL, cost report)
# came out as .elf, .bin and .hex (the CiA 402 image and its PIL variant
# among them), with nothing in the parameter sectors 1
# and 2 (check_flash_layout.py).  The pil tests and build.arm_* run on these
# images.  <compiler-launcher> (ccache, when the calling tree uses it) is
# passed on to the cross tree.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
# shellcheck source-path=SCRIPTDIR source=lib.sh
. "$here/lib.sh"

if [ $# -lt 2 ] || [ $# -gt 3 ]; then
    fja_fail "usage: $0 <cmake> <source-dir> [<compiler-launcher>]"
fi
cmake=$1
src=$2
launcher=${3:-}
tree=$src/build/stm32f405 # the stm32f405 preset's binaryDir

fja_need arm-none-eabi-gcc gcc-arm-none-eabi
fja_need arm-none-eabi-ar binutils-arm-none-eabi
fja_need arm-none-eabi-readelf binutils-arm-none-eabi
fja_need python3 python3
libc=$(arm-none-eabi-gcc -mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard \
    -print-file-name=libc.a)
[ -f "$libc" ] || fja_fail "newlib for Cortex-M4F not found; install the Debian package" \
    "'libnewlib-arm-none-eabi'"

cd "$src"
extra=()
if [ -n "$launcher" ]; then
    extra+=(-DCMAKE_C_COMPILER_LAUNCHER="$launcher")
fi
fja_step "configure the cross tree" "$cmake" --preset stm32f405 "${extra[@]}"
[ -f "$tree/CMakeCache.txt" ] || fja_fail "the stm32f405 preset did not configure $tree"
fja_step "build the cross tree" "$cmake" --build --preset stm32f405 --parallel "$(fja_jobs)"
fja_step "check the target libraries" bash "$here/check_arm_libs.sh" arm-none-eabi- "$tree" \
    fja_control fja_app fja_canopen fja_hal_cia402 fja_board_cia402

img="$tree/firmware/board/stm32f405"
for name in fja_stm32f405 fja_stm32f405_pil fja_stm32f405_cia402 fja_stm32f405_pil402; do
    for ext in elf bin hex map; do
        [ -s "$img/$name.$ext" ] || fja_fail "image $img/$name.$ext missing or empty"
    done
    echo "== image $name: $(arm-none-eabi-size "$img/$name.elf" | tail -1)"
    fja_step "parameter sectors of $name empty" python3 "$here/check_flash_layout.py" \
        arm-none-eabi-readelf "$img/$name"
done
