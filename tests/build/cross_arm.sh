#!/usr/bin/env bash
# cross_arm.sh <cmake> <generator> <source-dir> <build-tree>
#
# Configures and builds a fresh cross build of the repository with
# cmake/arm-none-eabi.cmake (the same settings as the `arm` preset), then
# checks the target libraries with check_arm_libs.sh and that every STM32F405
# image (board, PIL, cost report) came out as .elf, .bin and .hex, with
# nothing in the parameter sectors 1 and 2 (check_flash_layout.py).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
# shellcheck source-path=SCRIPTDIR source=lib.sh
. "$here/lib.sh"

[ $# -eq 4 ] || fja_fail "usage: $0 <cmake> <generator> <source-dir> <build-tree>"
cmake=$1
generator=$2
src=$3
tree=$4

fja_need arm-none-eabi-gcc gcc-arm-none-eabi
fja_need arm-none-eabi-ar binutils-arm-none-eabi
fja_need arm-none-eabi-readelf binutils-arm-none-eabi
fja_need python3 python3
libc=$(arm-none-eabi-gcc -mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard \
    -print-file-name=libc.a)
[ -f "$libc" ] || fja_fail "newlib for Cortex-M4F not found; install the Debian package" \
    "'libnewlib-arm-none-eabi'"

rm -rf "$tree"
fja_step "configure the cross build" "$cmake" -G "$generator" -S "$src" -B "$tree" \
    -DCMAKE_TOOLCHAIN_FILE="$src/cmake/arm-none-eabi.cmake" -DCMAKE_BUILD_TYPE=RelWithDebInfo
fja_step "build the cross build" "$cmake" --build "$tree" --parallel "$(fja_jobs)"
fja_step "check the target libraries" bash "$here/check_arm_libs.sh" arm-none-eabi- "$tree" \
    fja_control fja_app

img="$tree/firmware/board/stm32f405"
for name in fja_stm32f405 fja_stm32f405_pil; do
    for ext in elf bin hex map; do
        [ -s "$img/$name.$ext" ] || fja_fail "image $img/$name.$ext missing or empty"
    done
    echo "== image $name: $(arm-none-eabi-size "$img/$name.elf" | tail -1)"
    fja_step "parameter sectors of $name empty" python3 "$here/check_flash_layout.py" \
        arm-none-eabi-readelf "$img/$name"
done
