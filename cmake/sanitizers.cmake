# SPDX-License-Identifier: Apache-2.0
# FJA_SANITIZE=ON builds every target of the (host) tree with AddressSanitizer
# and UndefinedBehaviorSanitizer; any report aborts the program, so a test that
# triggers one fails.  Used by the `asan` preset and the build.sanitizers test.
option(FJA_SANITIZE "Build with -fsanitize=address,undefined (host only)" OFF)
# FJA_FUZZ=ON (clang only) adds libFuzzer's instrumentation to the sanitizer
# build and defines the targets of tests/fuzz.
option(FJA_FUZZ "Sanitizer build with libFuzzer instrumentation and the fuzz targets (clang)" OFF)
if(FJA_FUZZ)
  set(FJA_SANITIZE ON)
  if(NOT CMAKE_C_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "FJA_FUZZ needs clang (libFuzzer): -DCMAKE_C_COMPILER=clang")
  endif()
  # glibc's NAN and INFINITY are floats under clang, so double code that
  # assigns them trips -Wdouble-promotion; gcc's build keeps it an error.
  add_compile_options(-fsanitize=fuzzer-no-link -Wno-error=double-promotion)
endif()

if(FJA_SANITIZE)
  if(CMAKE_CROSSCOMPILING)
    message(FATAL_ERROR "FJA_SANITIZE is for host builds; the cross build has no sanitizer runtime")
  endif()
  set(FJA_SANITIZE_FLAGS
    -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_compile_options(${FJA_SANITIZE_FLAGS})
  add_link_options(${FJA_SANITIZE_FLAGS})
endif()
