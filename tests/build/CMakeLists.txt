# Build checks, label `build`: they run with the normal ctest.
#
#   build.cross_arm    the `stm32f405` preset's tree (build/stm32f405 of the source
#                      directory) configured and built, then check_arm_libs.sh on
#                      libfja_control.a, libfja_app.a, libfja_canopen.a, libfja_hal_cia402.a,
#                      libfja_board_cia402.a and the images' layout
#   build.sanitizers   the `asan` presets (build/asan): configure, build, and its
#                      ctest, labels unit and integration
#   build.cppcheck     cppcheck (warning, performance, portability) on firmware/ and hal/
#   build.clang_tidy   clang-tidy (.clang-tidy: bugprone-*, clang-analyzer-*, cert-*) on
#                      firmware/ and hal/, with this tree's compile commands
#   build.fuzz         the `fuzz` preset's clang tree (build/fuzz: libFuzzer + ASan +
#                      UBSan), each target of tests/fuzz run 5000 times from its corpus
#   build.commit_subjects  every commit subject since commit_subjects_since is
#                      72 characters or fewer with an area prefix (CONTRIBUTING.md);
#                      build.commit_subjects_catches feeds it subjects that break it
#   build.format       clang-format 14 --dry-run -Werror (.clang-format) on every C and
#                      C++ source of firmware/, hal/, host_sim/, tools/ and tests/;
#                      tools/format.sh fixes what it reports
#   build.retval       check_retval.py: every function of the headers that returns a
#                      result code has an @retval line per code, each defined in fja_err.h
#
# The three nested trees are the presets' own trees, shared with a developer
# who builds those presets, and built incrementally: a full run builds each
# once, and a second run only what changed.  They pass this tree's compiler
# launcher (ccache) on.
#
# In the cross build itself (the `stm32f405` preset) only build.arm_libs is
# defined: the same library check on that tree's own libraries.
#
# None of them is ever skipped: a missing tool fails the test and names the
# Debian package to install (tools/setup.sh --deps-only installs them all).
# The nested trees are configured with FJA_BUILD_CHECKS=OFF so that they do
# not define these tests again.

option(FJA_BUILD_CHECKS "Define the build.* tests (cross build, sanitizers, cppcheck)" ON)
if(NOT FJA_BUILD_CHECKS)
  return()
endif()

set(_scripts ${CMAKE_CURRENT_SOURCE_DIR})

if(CMAKE_CROSSCOMPILING)
  if(NOT DEFINED FJA_ARM_PREFIX)
    set(FJA_ARM_PREFIX arm-none-eabi-)  # set by cmake/arm-none-eabi.cmake
  endif()
  add_test(NAME build.arm_libs
    COMMAND bash ${_scripts}/check_arm_libs.sh ${FJA_ARM_PREFIX} ${CMAKE_BINARY_DIR}
            fja_control fja_app fja_canopen)
  set_tests_properties(build.arm_libs PROPERTIES LABELS build TIMEOUT 120)
  return()
endif()

add_test(NAME build.cross_arm
  COMMAND bash ${_scripts}/cross_arm.sh
          ${CMAKE_COMMAND} ${PROJECT_SOURCE_DIR} "${CMAKE_C_COMPILER_LAUNCHER}")
set_tests_properties(build.cross_arm PROPERTIES LABELS build TIMEOUT 900
                     FIXTURES_SETUP fja_arm_images)

add_test(NAME build.sanitizers
  COMMAND bash ${_scripts}/sanitizers.sh
          ${CMAKE_COMMAND} ${CMAKE_CTEST_COMMAND} ${CMAKE_C_COMPILER}
          ${PROJECT_SOURCE_DIR} "${CMAKE_C_COMPILER_LAUNCHER}")
# It builds the whole tree on every core: run it alone.
set_tests_properties(build.sanitizers PROPERTIES LABELS build TIMEOUT 3000 RUN_SERIAL TRUE)

add_test(NAME build.cppcheck
  COMMAND bash ${_scripts}/cppcheck.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/cppcheck)
set_tests_properties(build.cppcheck PROPERTIES LABELS build TIMEOUT 900)

add_test(NAME build.fuzz
  COMMAND bash ${_scripts}/fuzz.sh ${CMAKE_COMMAND} ${PROJECT_SOURCE_DIR}
          ${CMAKE_BINARY_DIR}/fuzz-run 5000 0 "${CMAKE_C_COMPILER_LAUNCHER}")
set_tests_properties(build.fuzz PROPERTIES LABELS build TIMEOUT 900)

add_test(NAME build.clang_tidy
  COMMAND bash ${_scripts}/clang_tidy.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(build.clang_tidy PROPERTIES LABELS build TIMEOUT 900)

# Layering: includes and link dependencies point down only
# (check_layering.py states the layers), and the check fails on an upward
# include added to a copy of the sources.
add_test(NAME build.layering
  COMMAND python3 ${_scripts}/check_layering.py --cmake=${CMAKE_COMMAND}
          ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR})
add_test(NAME build.layering_catches_upward
  COMMAND bash ${_scripts}/check_layering_catches.sh ${PROJECT_SOURCE_DIR}
          ${CMAKE_BINARY_DIR}/layering-upward)
set_tests_properties(build.layering build.layering_catches_upward PROPERTIES
                     LABELS build TIMEOUT 120)

# Every function of firmware/, hal/, host_sim/ and tools/ that returns a
# result code lists its codes, one @retval line each, each a code of
# fja_err.h (check_retval.py states the rule); the second test runs the
# check on a header that breaks each rule once.
add_test(NAME build.retval
  COMMAND python3 ${_scripts}/check_retval.py ${PROJECT_SOURCE_DIR})
add_test(NAME build.retval_catches
  COMMAND python3 ${_scripts}/check_retval.py --self-test ${PROJECT_SOURCE_DIR})
set_tests_properties(build.retval build.retval_catches PROPERTIES LABELS build TIMEOUT 120)

# Every source file names its license (SPDX, Apache-2.0: LICENSE).
add_test(NAME build.spdx COMMAND bash ${_scripts}/check_spdx.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(build.spdx PROPERTIES LABELS build TIMEOUT 300)

# Commit subjects since tests/build/commit_subjects_since (CONTRIBUTING.md).
add_test(NAME build.commit_subjects
  COMMAND bash ${_scripts}/check_commits.sh ${PROJECT_SOURCE_DIR})
add_test(NAME build.commit_subjects_catches
  COMMAND bash ${_scripts}/check_commits_catches.sh)
set_tests_properties(build.commit_subjects build.commit_subjects_catches PROPERTIES
                     LABELS build TIMEOUT 120)

add_test(NAME build.format
  COMMAND bash ${_scripts}/check_format.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(build.format PROPERTIES LABELS build TIMEOUT 300)
