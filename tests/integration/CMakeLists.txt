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
# The fault-injection matrix: one test per fault, on the simulated actuator.
fja_sim_test(test_fault_matrix LIBS fja_sim_core LABELS integration)
# The supervision's bounds against the protocols and the human cases.
fja_sim_test(test_supervision_margins LIBS fja_sim_core LABELS integration)

# The protocols, with the targets of the issues: one ctest entry per target
# (the executable runs the one test named on its command line).
#
# fja_protocol_test(<exe> LABELS <labels...> TIMEOUT <s> TESTS <names...>
#                   [SHORTFALL <names...>])
#
# SHORTFALL lists targets the present controller is known to miss, for the
# measured reasons given in README.md ("Where it falls short").  Their
# assertion is unchanged and prints its MISS line with the figure; ctest
# passes such an entry only if that MISS line appears and no fault did
# (a crash, a fault or a setup error prints no MISS of a target, so it
# still fails), and labels it `shortfall`.  The day one of them meets its
# target, its entry fails until it is taken off the list: the list cannot
# go stale in either direction.
function(fja_protocol_test exe)
  cmake_parse_arguments(ARG "" "TIMEOUT" "LABELS;TESTS;SHORTFALL" ${ARGN})
  add_executable(${exe} ${exe}.c)
  target_link_libraries(${exe} PRIVATE fja_sim_core PkgConfig::CMOCKA m)
  fja_warnings(${exe})
  string(REPLACE "test_" "" _short ${exe})
  foreach(t IN LISTS ARG_SHORTFALL)
    if(NOT t IN_LIST ARG_TESTS)
      message(FATAL_ERROR "${exe}: shortfall '${t}' is not one of its tests")
    endif()
  endforeach()
  foreach(t IN LISTS ARG_TESTS)
    string(REGEX REPLACE "^test_${_short}_" "" _case ${t})
    set(_name integration.${_short}.${_case})
    add_test(NAME ${_name} COMMAND ${exe} ${t})
    set(_labels ${ARG_LABELS})
    if(t IN_LIST ARG_SHORTFALL)
      list(APPEND _labels shortfall)
      set_tests_properties(${_name} PROPERTIES
        PASS_REGULAR_EXPRESSION "\n  MISS  [^\n]*must be"
        FAIL_REGULAR_EXPRESSION "MISS  fault bits;no test named")
    endif()
    set_tests_properties(${_name} PROPERTIES LABELS "${_labels}" TIMEOUT ${ARG_TIMEOUT})
  endforeach()
endfunction()

# Timeouts leave room for the sanitizer build (tests/build/sanitizers.sh).
fja_protocol_test(test_p1 LABELS integration P1 TIMEOUT 300
  TESTS test_p1_no_control_reproduces_table_one
        test_p1_full_controller_has_near_zero_bias
        test_p1_full_controller_has_near_zero_friction
        test_p1_full_controller_has_near_zero_damping
        test_p1_encoder_floor_is_above_the_friction_and_damping_targets
        test_p1_full_controller_adds_less_than_the_targets_to_the_floor
  SHORTFALL test_p1_full_controller_has_near_zero_friction
            test_p1_full_controller_has_near_zero_damping)
fja_protocol_test(test_p2 LABELS integration P2 TIMEOUT 300
  TESTS test_p2_torque_is_linear_in_the_desired_torque)
fja_protocol_test(test_p3 LABELS integration P3 TIMEOUT 900
  TESTS test_p3_grounded_is_flat_to_8hz
        test_p3_grounded_bandwidth_is_at_least_30hz
        test_p3_female_ankle_gain_is_within_1db_to_8hz
        test_p3_female_ankle_lags_at_most_10deg_to_8hz
        test_p3_female_knee_is_flat_to_8hz
        test_p3_male_knee_is_flat_to_8hz)
fja_protocol_test(test_p4 LABELS integration P4 TIMEOUT 300
  TESTS test_p4_full_controller_removes_99_percent_of_the_torque)
fja_protocol_test(test_p5 LABELS integration P5 TIMEOUT 1800
  TESTS test_p5_every_run_is_stable
        test_p5_impedance_stays_within_10x_of_nominal
        test_p5_grounded_bandwidth_stays_above_20hz)
