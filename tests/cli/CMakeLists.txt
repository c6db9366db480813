# Every tool's command line behaves the same way (check_cli.sh): help exits
# 0, an unknown option names itself, usage errors exit 2, run-time
# failures 1.  Label cli; a few seconds in all.
set(_check ${CMAKE_CURRENT_SOURCE_DIR}/check_cli.sh)
foreach(_tool fja_sim bench_sim fja_design fja_ident_run fja_vdrive)
  add_test(NAME cli.${_tool} COMMAND sh ${_check} ${_tool} $<TARGET_FILE:${_tool}>)
endforeach()
add_test(NAME cli.fja_ident_fit COMMAND sh ${_check} fja_ident_fit $<TARGET_FILE:fja_ident_fit>)
set_tests_properties(cli.fja_ident_fit PROPERTIES
  ENVIRONMENT "IDENT_RUN=$<TARGET_FILE:fja_ident_run>")
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME cli.plot_results COMMAND sh ${_check} plot_results
           ${PROJECT_SOURCE_DIR}/tools/plot/plot_results.py ${Python3_EXECUTABLE})
  add_test(NAME cli.trade_space COMMAND sh ${_check} trade_space
           ${PROJECT_SOURCE_DIR}/tools/plot/trade_space.py ${Python3_EXECUTABLE})
  set_tests_properties(cli.trade_space PROPERTIES
    ENVIRONMENT "DESIGN=$<TARGET_FILE:fja_design>")
  # fja_node --drive-config on eds2cfg.py's output of docs/cia402.eds and corruptions of it.
  add_test(NAME cli.fja_node_drive_config
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/fja_node_drive_config.sh
                   $<TARGET_FILE:fja_node> ${Python3_EXECUTABLE}
                   ${PROJECT_SOURCE_DIR}/tools/canopen/eds2cfg.py
                   ${PROJECT_SOURCE_DIR}/docs/cia402.eds)
  # One name per parameter: fja_ident_fit's and the calibration's output files load into
  # fja_node (--params) and fja_sim by the table's names; nothing writes a name it does not know.
  # The table comes from the fja package (python/fja/params.py), which needs python3-can:
  # Debian's python3, as for python.unit (tests/python).
  if(EXISTS /usr/bin/python3)
    set(_names_python /usr/bin/python3)
  else()
    set(_names_python ${Python3_EXECUTABLE})
  endif()
  add_test(NAME cli.param_names
           COMMAND ${_names_python} ${CMAKE_CURRENT_SOURCE_DIR}/param_names.py
                   $<TARGET_FILE:fja_sim> $<TARGET_FILE:fja_node> $<TARGET_FILE:fja_ident_run>
                   $<TARGET_FILE:fja_ident_fit> ${PROJECT_SOURCE_DIR})
  set_tests_properties(cli.param_names PROPERTIES ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1")
endif()
get_property(_cli_tests DIRECTORY PROPERTY TESTS)
set_tests_properties(${_cli_tests} PROPERTIES LABELS cli TIMEOUT 120)
