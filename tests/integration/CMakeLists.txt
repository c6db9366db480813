# Closed-loop tests of the real firmware against the plant simulator, one
# executable per protocol of EVALUATION.md (labels integration and P1..P5),
# and unit tests of the simulator itself (label unit).  They link
# fja_sim_core, the same library code fja_sim runs, so a figure the tests
# check is the figure fja_sim prints.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CMOCKA REQUIRED IMPORTED_TARGET cmocka)

# fja_sim_test(<name> LIBS <libs...> LABELS <labels...> [TIMEOUT <s>])
function(fja_sim_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "LIBS;LABELS" ${ARGN})
  add_executable(${name} ${name}.c)
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} PkgConfig::CMOCKA m)
  fja_warnings(${name})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 120)
  endif()
  list(GET ARG_LABELS 0 _kind)
  string(REPLACE "test_" "" _short ${name})
  add_test(NAME ${_kind}.${_short} COMMAND ${name})
  set_tests_properties(${_kind}.${_short} PROPERTIES LABELS "${ARG_LABELS}" TIMEOUT ${ARG_TIMEOUT})
endfunction()

# The simulator's own parts.
fja_sim_test(test_sim_plant LIBS fja_sim_plant LABELS unit)
fja_sim_test(test_sim_params LIBS fja_sim_core LABELS unit)
fja_sim_test(test_sim_analysis LIBS fja_sim_core LABELS unit)
fja_sim_test(test_hal_sim LIBS fja_hal_sim LABELS unit)

# The real application step on the simulated actuator, over CAN, with
# injected encoder faults.
fja_sim_test(test_sim_can LIBS fja_sim_core LABELS integration)

# The protocols, with the targets of the issues.  Timeouts leave room for
# the sanitizer build (tests/build/sanitizers.sh), several times slower.
fja_sim_test(test_p1 LIBS fja_sim_core LABELS integration P1 TIMEOUT 300)
fja_sim_test(test_p2 LIBS fja_sim_core LABELS integration P2 TIMEOUT 300)
fja_sim_test(test_p3 LIBS fja_sim_core LABELS integration P3 TIMEOUT 900)
fja_sim_test(test_p4 LIBS fja_sim_core LABELS integration P4 TIMEOUT 300)
fja_sim_test(test_p5 LIBS fja_sim_core LABELS integration P5 TIMEOUT 1800)
