# Closed-loop tests of the real firmware against the plant simulator, one
# executable per protocol of docs/protocols.md (labels integration and P1..P5),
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
fja_sim_test(test_sim_plant LIBS fja_sim_core LABELS unit)
fja_sim_test(test_sim_params LIBS fja_sim_core LABELS unit)
fja_sim_test(test_sim_analysis LIBS fja_sim_core LABELS unit)
fja_sim_test(test_hal_sim LIBS fja_hal_sim LABELS unit)

# The real application step on the simulated actuator, over CAN, with
# injected encoder faults.
fja_sim_test(test_sim_can LIBS fja_sim_core LABELS integration)
# The fault-injection matrix: one test per fault, on the simulated actuator.
fja_sim_test(test_fault_matrix LIBS fja_sim_core LABELS integration)
# Bumpless enable and resume: the first 50 ms against the steady current.
fja_sim_test(test_enable_kick LIBS fja_sim_core LABELS integration TIMEOUT 300)
# The supervision's bounds against the protocols and the human cases.
fja_sim_test(test_supervision_margins LIBS fja_sim_core LABELS integration TIMEOUT 600)
# The encoders against the plant model: frozen readings caught, and no trip where none belongs.
fja_sim_test(test_sensor_frozen LIBS fja_sim_core LABELS integration TIMEOUT 600)
# Drifting and slipped encoder readings: which cause stops them, when, at what torque error.
fja_sim_test(test_sensor_drift LIBS fja_sim_core LABELS integration TIMEOUT 300)
# Two undeclared ticks: the supervision latches OSCILLATION within 100 ms.
fja_sim_test(test_osc_supervision LIBS fja_sim_core LABELS integration TIMEOUT 300)
# The same check under the 14-bit joint encoder's reading noise: no false trip, the true ones stay.
fja_sim_test(test_osc_noise LIBS fja_sim_core LABELS integration TIMEOUT 600)
# White joint-encoder noise each joint class's design tolerates on its own case.
fja_sim_test(test_noise_tolerance LIBS fja_sim_core LABELS integration TIMEOUT 600)
# One encoder latched older than the other, undeclared and declared: P1 and P4.
fja_sim_test(test_sample_age LIBS fja_sim_core LABELS integration TIMEOUT 300)

# The protocols, with the targets of the issues: one ctest entry per target
# (the executable runs the one test named on its command line).
#
# fja_protocol_test(<exe> LABELS <labels...> TIMEOUT <s> TESTS <names...>
#                   [SHORTFALL <names...>] [SHARED])
#
# SHORTFALL lists targets the present controller is known to miss, for the
# measured reasons given in docs/results.md.  Such an
# entry runs with --shortfall and is labelled `shortfall`: it passes only if
# its target is missed AND its figure is finite and within the bound the
# test writes out (the floor plus a margin, or the measured figure plus a
# margin), with no fault; so a regression fails it, and so does the day the
# target is met (the list cannot go stale; sim_test_util.h).
#
# SHARED: the executable's group setup runs the protocol once, in a fixture
# entry (<label>.<exe>.run, `--fill`), which writes the result to a file in
# the build tree; the target entries read it (`--cache`).  Run alone, an
# entry still works: ctest adds the fixture entry, and without the file the
# entry runs the protocol itself.
function(fja_protocol_test exe)
  cmake_parse_arguments(ARG "SHARED" "TIMEOUT" "LABELS;TESTS;SHORTFALL" ${ARGN})
  add_executable(${exe} ${exe}.c)
  target_link_libraries(${exe} PRIVATE fja_sim_core PkgConfig::CMOCKA m)
  fja_warnings(${exe})
  string(REPLACE "test_" "" _short ${exe})
  foreach(t IN LISTS ARG_SHORTFALL)
    if(NOT t IN_LIST ARG_TESTS)
      message(FATAL_ERROR "${exe}: shortfall '${t}' is not one of its tests")
    endif()
  endforeach()
  set(_cache_args)
  if(ARG_SHARED)
    set(_cache ${CMAKE_CURRENT_BINARY_DIR}/${exe}.results)
    set(_cache_args --cache ${_cache})
    add_test(NAME integration.${_short}.run COMMAND ${exe} ${_cache_args} --fill)
    set_tests_properties(integration.${_short}.run PROPERTIES
      LABELS "${ARG_LABELS}" TIMEOUT ${ARG_TIMEOUT} FIXTURES_SETUP ${exe}_results)
  endif()
  foreach(t IN LISTS ARG_TESTS)
    string(REGEX REPLACE "^test_${_short}_" "" _case ${t})
    set(_name integration.${_short}.${_case})
    set(_args ${_cache_args})
    set(_labels ${ARG_LABELS})
    if(t IN_LIST ARG_SHORTFALL)
      list(APPEND _labels shortfall)
      list(APPEND _args --shortfall)
    endif()
    add_test(NAME ${_name} COMMAND ${exe} ${_args} ${t})
    set_tests_properties(${_name} PROPERTIES LABELS "${_labels}" TIMEOUT ${ARG_TIMEOUT})
    if(ARG_SHARED)
      set_tests_properties(${_name} PROPERTIES FIXTURES_REQUIRED ${exe}_results)
    endif()
  endforeach()
endfunction()


# Timeouts leave room for the sanitizer build (tests/build/sanitizers.sh).
fja_protocol_test(test_p1 LABELS integration P1 TIMEOUT 600 SHARED
  TESTS test_p1_no_control_reproduces_table_one
        test_p1_full_controller_has_near_zero_bias
        test_p1_full_controller_has_near_zero_friction
        test_p1_full_controller_has_near_zero_damping
        test_p1_full_controller_worst_phase_friction
        test_p1_full_controller_worst_phase_damping
        test_p1_command_rms_is_at_most_3nm
        test_p1_command_never_reaches_the_current_limit
        test_p1_encoder_floor_is_above_the_worst_phase_damping_target
        test_p1_full_controller_adds_less_than_the_targets_to_the_floor
        test_p1_24bit_joint_controller_adds_little_to_the_two_floors
        test_p1_24bit_joint_residual_goes_with_a_finer_motor_encoder
        test_p1_hires_start_phases_are_eighths_of_its_count
        test_p1_hires_encoder_floor_is_far_below_the_14bit_floor
        test_p1_hires_full_controller_meets_the_19bit_targets)
fja_protocol_test(test_p2 LABELS integration P2 TIMEOUT 300
  TESTS test_p2_slope_is_one
        test_p2_offset_is_within_the_half_count_floor
        test_p2_deviation_from_the_desired_torque_is_small
        test_p2_torque_is_linear_in_the_desired_torque
        test_p2_hires_meets_the_same_targets)
fja_protocol_test(test_p3 LABELS integration P3 TIMEOUT 900 SHARED
  TESTS test_p3_grounded_is_flat_to_8hz
        test_p3_grounded_bandwidth_is_at_least_30hz
        test_p3_female_ankle_gain_is_within_1db_to_8hz
        test_p3_female_ankle_lags_at_most_10deg_to_8hz
        test_p3_female_knee_is_flat_to_8hz
        test_p3_male_knee_is_flat_to_8hz
        test_p3_male_hip_is_within_1db_and_10deg_to_8hz
        test_p3_every_case_names_its_class
        test_p3_hires_every_case_is_within_1db_to_8hz)
fja_protocol_test(test_p4 LABELS integration P4 TIMEOUT 300
  TESTS test_p4_full_controller_removes_99_percent_of_the_torque
        test_p4_command_rms_is_at_most_3nm
        test_p4_command_never_reaches_the_current_limit
        test_p4_every_class_design_is_run
        test_p4_hires_full_controller_removes_99_percent_of_the_torque
        test_p4_hires_command_rms_is_at_most_1_5nm
  SHORTFALL test_p4_hires_command_rms_is_at_most_1_5nm)
fja_protocol_test(test_p5 LABELS integration P5 TIMEOUT 1800 SHARED
  TESTS test_p5_runs_are_the_revised_list
        test_p5_every_run_is_stable
        test_p5_hires_every_run_is_stable
        test_p5_two_undeclared_ticks_latch_oscillation_within_100ms
        test_p5_hires_two_undeclared_ticks_latch_oscillation_within_100ms
        test_p5_ring_down_settles_within_half_a_second
        test_p5_ring_down_floors_explain_the_short_runs
        test_p5_every_case_of_p3_ran
        test_p5_noise_friction_is_at_most_5e4
        test_p5_noise_damping_is_at_most_2e4
        test_p5_noise_transparency_is_within_1_5_percent
        test_p5_impedance_stays_within_10x_of_nominal
        test_p5_grounded_bandwidth_stays_above_20hz
  SHORTFALL test_p5_every_run_is_stable
            test_p5_hires_every_run_is_stable
            test_p5_ring_down_settles_within_half_a_second)
# The ankle class's design on the free ankle, one tick late and with the
# slow current loops: P5's hold, not only its grounded one (docs/results.md).
fja_protocol_test(test_ankle_ringing LABELS integration P5 TIMEOUT 300
  TESTS test_ankle_ringing_free_ankle_hold_is_quiet
        test_ankle_ringing_free_ankle_hold_one_late_tick_is_quiet
        test_ankle_ringing_free_ankle_hold_1ms_loop_is_quiet
        test_ankle_ringing_free_ankle_hold_1_5ms_loop_is_quiet
        test_ankle_ringing_one_late_tick_is_quiet_without_friction
  SHORTFALL test_ankle_ringing_free_ankle_hold_one_late_tick_is_quiet
            test_ankle_ringing_free_ankle_hold_1ms_loop_is_quiet
            test_ankle_ringing_free_ankle_hold_1_5ms_loop_is_quiet)
fja_protocol_test(test_p6 LABELS integration P6 TIMEOUT 900 SHARED
  TESTS test_p6_every_declared_delay_is_stable
        test_p6_every_ring_down_settles_within_half_a_second
        test_p6_gain_is_within_1db_to_8hz
        test_p6_lag_is_within_5deg_plus_the_delay_to_8hz
        test_p6_grounded_bandwidth_is_at_least_25hz
        test_p6_transparency_is_within_1_5_percent)
# P6 under the cia402 actuation: the per-mille command and the synchronous
# PDO's tick, against the same targets.
fja_protocol_test(test_p6_cia402 LABELS integration P6 TIMEOUT 900 SHARED
  TESTS test_p6_cia402_every_declared_delay_is_stable
        test_p6_cia402_every_ring_down_settles_within_half_a_second
        test_p6_cia402_gain_is_within_1db_to_8hz
        test_p6_cia402_lag_is_within_5deg_plus_the_delay_to_8hz
        test_p6_cia402_grounded_bandwidth_is_at_least_25hz
        test_p6_cia402_transparency_is_within_1_5_percent)
# joint-angle path: the default's seven numerator taps against six
# (the command noise falls) and eight (less noise, but the ankle lags).
fja_protocol_test(test_joint_taps LABELS integration P1 P3 P4 TIMEOUT 300 SHARED
  TESTS test_joint_taps_seven_cut_the_command_noise
        test_joint_taps_eight_cut_more_but_the_ankle_lags)
# The joint classes: each class's design reaches its own runs and no other.
fja_protocol_test(test_joint_classes LABELS integration P1 P3 P4 TIMEOUT 600 SHARED
  TESTS test_joint_classes_default_designs_are_the_shared_one
        test_joint_classes_an_ankle_design_reaches_only_the_ankle)
# The firmware's design per joint class against the class targets.
fja_protocol_test(test_class_designs LABELS integration P1 P3 P4 TIMEOUT 600 SHARED
  TESTS test_class_designs_knee_command_is_at_most_3nm
        test_class_designs_knees_are_within_1db_and_10deg_to_8hz
        test_class_designs_hip_command_is_at_most_3nm
        test_class_designs_hip_is_within_1db_and_10deg_to_8hz
        test_class_designs_ankle_command_is_below_the_shared_design
        test_class_designs_each_class_runs_its_firmware_design)
fja_protocol_test(test_class_designs_hires LABELS integration P1 P3 P4 TIMEOUT 600 SHARED
  TESTS test_class_designs_hires_ankle_p1_meets_the_19bit_targets
        test_class_designs_hires_knee_p1_meets_the_19bit_targets
        test_class_designs_hires_hip_p1_meets_the_19bit_targets
        test_class_designs_hires_p4_is_never_at_the_limit
        test_class_designs_hires_cases_are_within_1db_and_their_lag
        test_class_designs_hires_cases_have_no_fault_one_tick_late
        test_class_designs_hires_each_class_runs_its_fine_design)
# declared current-loop time constant: P5's stability verdict on
# a 2 ms current loop, declared and undeclared.
fja_protocol_test(test_current_lag LABELS integration P5 TIMEOUT 300
  TESTS test_current_lag_declared_2ms_loop_is_stable
        test_current_lag_undeclared_2ms_loop_is_not_stable
        test_current_lag_undeclared_2_5ms_loop_fails_the_ring_down
        test_current_lag_declared_2_5ms_loop_passes_the_ring_down)
# joint-encoder calibration: protocol CAL (the calibration run, 16
# revolutions, then P1 and P4 against the error-free encoder), and eight
# draws of it.
fja_protocol_test(test_encoder_cal LABELS integration CAL TIMEOUT 600 SHARED
  TESTS test_encoder_cal_run_is_accepted
        test_encoder_cal_fit_matches_the_true_error
        test_encoder_cal_uncalibrated_encoder_is_far_off
        test_encoder_cal_p1_friction_within_1_5x_or_2e5
        test_encoder_cal_p1_worst_phase_friction_within_1_5x_or_2e5
        test_encoder_cal_p1_worst_phase_damping_within_1_5x_or_2e5
        test_encoder_cal_p4_within_1_5x
        test_encoder_cal_p1_bias_within_2e5
        test_encoder_cal_p1_damping_within_1_5x_or_2e5
        test_encoder_cal_eight_draws_meet_every_target
  SHORTFALL test_encoder_cal_eight_draws_meet_every_target)
