# SPDX-License-Identifier: Apache-2.0
# Host builds without sanitizers (the simulator, its benchmark and the tests
# that run it) are optimised across translation units: the 1 kHz loop calls
# through firmware, HAL and plant once per tick, and link-time inlining of
# those small calls is worth about 10 % of the simulation speed, -O3 another
# 8 % (tools/bench/bench_sim).  Neither changes a floating-point result: no
# -ffast-math, and baseline x86-64 has no FMA to contract into.  The cross
# build keeps the build type's flags; sanitizer builds stay as they are.
if(NOT CMAKE_CROSSCOMPILING AND NOT FJA_SANITIZE)
  include(CheckIPOSupported)
  check_ipo_supported(RESULT fja_ipo_ok OUTPUT fja_ipo_msg LANGUAGES C)
  if(fja_ipo_ok)
    set(CMAKE_INTERPROCEDURAL_OPTIMIZATION ON)
  else()
    message(STATUS "link-time optimisation not available: ${fja_ipo_msg}")
  endif()
  if(CMAKE_BUILD_TYPE MATCHES "^(Release|RelWithDebInfo)$")
    add_compile_options(-O3)
  endif()
endif()
