# SPDX-License-Identifier: Apache-2.0
# Cross toolchain for the target MCU: ARM Cortex-M4F, bare metal, newlib.
#
#   cmake --preset stm32f405  (or: cmake -S . -B build/stm32f405 \
#                               -DCMAKE_TOOLCHAIN_FILE=cmake/arm-none-eabi.cmake)
#
# Debian packages: gcc-arm-none-eabi, binutils-arm-none-eabi, libnewlib-arm-none-eabi.
#
# The FPU is single precision only (FPv4-SP-D16, hard-float calling convention):
# float arithmetic compiles to VFP instructions, anything in double becomes a
# call into the soft-float library (__aeabi_d*).  The project's warnings
# (-Wdouble-promotion -Werror, see cmake/warnings.cmake) stop implicit doubles
# at compile time and tests/build/check_arm_libs.sh rejects any that remain.
#
# Setting CMAKE_SYSTEM_NAME makes CMAKE_CROSSCOMPILING true, so the top-level
# CMakeLists.txt builds firmware/ only (no hal backends, simulator, tools or
# host tests).

set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)

set(FJA_ARM_PREFIX arm-none-eabi- CACHE STRING "Prefix of the cross tools")

set(CMAKE_C_COMPILER   ${FJA_ARM_PREFIX}gcc)
set(CMAKE_CXX_COMPILER ${FJA_ARM_PREFIX}g++)
set(CMAKE_ASM_COMPILER ${FJA_ARM_PREFIX}gcc)
set(CMAKE_AR           ${FJA_ARM_PREFIX}ar CACHE FILEPATH "Archiver")
set(CMAKE_RANLIB       ${FJA_ARM_PREFIX}ranlib CACHE FILEPATH "Ranlib")
set(CMAKE_OBJCOPY      ${FJA_ARM_PREFIX}objcopy CACHE FILEPATH "Objcopy")
set(CMAKE_SIZE         ${FJA_ARM_PREFIX}size CACHE FILEPATH "Size")

# There is no startup code or linker script in the compiler checks: test by
# building a static library instead of linking an executable.
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

set(FJA_ARM_CPU_FLAGS "-mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard")

# Link-time optimisation: an image is optimised as a whole, so the tick's
# many small calls across files (the application, its supervision, the
# controller and its filters, the HAL parts) are inlined, which shortens the
# tick and its stack (docs/compute.md measures the image).  -ffat-lto-objects keeps
# machine code in every object too, so the static libraries stay ordinary
# Cortex-M4F libraries (tests/build/check_arm_libs.sh reads them).  Floating
# point is unchanged by it: -std=c11 keeps -ffp-contract=off, so no
# multiply-add is fused across the inlined calls either.
set(FJA_ARM_LTO_FLAGS "-flto -ffat-lto-objects")

# _INIT variables seed CMAKE_<LANG>_FLAGS once, in the first configure;
# the per-configuration flags (-O2 -g ...) come from CMAKE_BUILD_TYPE.
set(CMAKE_C_FLAGS_INIT
    "${FJA_ARM_CPU_FLAGS} ${FJA_ARM_LTO_FLAGS} -ffunction-sections -fdata-sections")
set(CMAKE_CXX_FLAGS_INIT
    "${FJA_ARM_CPU_FLAGS} ${FJA_ARM_LTO_FLAGS} -ffunction-sections -fdata-sections")
set(CMAKE_ASM_FLAGS_INIT "${FJA_ARM_CPU_FLAGS}")
# For a board image linked later: newlib-nano, no OS stubs, drop unused sections.
set(CMAKE_EXE_LINKER_FLAGS_INIT
    "${FJA_ARM_CPU_FLAGS} -flto --specs=nano.specs --specs=nosys.specs -Wl,--gc-sections")

# Look for libraries and headers in the target sysroot only, programs on the host.
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
