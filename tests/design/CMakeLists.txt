# Cross-checks of the host design tool (tools/design), label `design`:
#   test_design_device   the device's float32 design (fja_design_solve) against
#                        the tool's double design: gains, Riccati solution and
#                        residual, ZOH model, filter responses 0..500 Hz
#   test_design_sim_p3   the tool's predicted Z_tau against the simulator's P3
#                        on linear plant settings (0.1 dB, 1 degree, to 50 Hz)
#   test_design_quant    the tool's predicted RMS of tau_A from the CiA 402
#                        per-mille command against the simulator's (15 %)
#   test_design_classes  stage 2 of the per-class search (Q's corner, the LQ
#                        weight): the grid, the choice's targets, one real run
#   test_design_class_table  the firmware's class designs (fja_defaults.c)
#                        against the tool's stage 2 run on them: its chosen
#                        q_hz and lq_r are the table's (14-bit; _hires 19-bit)
enable_language(CXX)

function(fja_design_test name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE fja_design_model)
  target_compile_options(${name} PRIVATE -Wall -Wextra -Werror -Wshadow)
  set_target_properties(${name} PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON
                                           CXX_EXTENSIONS OFF)
  string(REPLACE "test_" "" _short ${name})
  add_test(NAME design.${_short} COMMAND ${name})
  set_tests_properties(design.${_short} PROPERTIES LABELS design TIMEOUT 300)
endfunction()

fja_design_test(test_design_device)
fja_design_test(test_design_sim_p3)
fja_design_test(test_design_quant)
fja_design_test(test_design_classes)
fja_design_test(test_design_class_table)
add_test(NAME design.design_class_table_hires COMMAND test_design_class_table hires)
# Label design_table, not design: a minute or more each (the tool's second
# stage run on every class), so the fast loop (ctest --preset quick) leaves
# them to the full suite; run them after a change to fja_defaults.c's tables
# with ctest -L design_table.
set_tests_properties(design.design_class_table design.design_class_table_hires PROPERTIES
                     LABELS design_table TIMEOUT 900)
