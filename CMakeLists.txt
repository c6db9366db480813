# SPDX-License-Identifier: Apache-2.0
cmake_minimum_required(VERSION 3.20)
project(fja_firmware VERSION 0.1.0 LANGUAGES C)

# Flexible joint actuator torque-control firmware.
#   firmware/  control core + application step (pure C, builds for host and MCU)
#   hal/       the hardware contract and its backends
#   host_sim/  plant simulator and the paper's experiments (host only)
#   tests/     cmocka unit tests and closed-loop integration tests (host only)
#   tools/     host programs (benchmarks, design and analysis)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# The presets (CMakePresets.json) choose the build type; a bare
# `cmake -S . -B build` gets the same optimised build with debug info.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

# The layering check (tests/build/check_layering.py) reads the link graph
# from CMake's file API; this query makes every configure write it.
file(WRITE "${CMAKE_BINARY_DIR}/.cmake/api/v1/query/codemodel-v2" "")

include(cmake/warnings.cmake)
include(cmake/sanitizers.cmake)
include(cmake/host_speed.cmake)

add_subdirectory(firmware)
if(NOT CMAKE_CROSSCOMPILING)
  # The plant model sits below hal/sim, the backend that drives it.
  add_subdirectory(host_sim/plant)
endif()
add_subdirectory(hal)
# The STM32F405 board: its tick logic and clock tree build everywhere (unit
# tests); the images (.elf/.bin/.hex) only in the cross build.
add_subdirectory(firmware/board/stm32f405)

if(NOT CMAKE_CROSSCOMPILING)
  enable_testing()
  add_subdirectory(host_sim)
  add_subdirectory(tools)
  add_subdirectory(tests)
else()
  # Cross build (cmake/arm-none-eabi.cmake): firmware/ only.  Its ctest checks
  # the target libraries themselves (float ABI, no double helpers, no heap).
  enable_testing()
  add_subdirectory(tests/build)
endif()
