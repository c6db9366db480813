# One cmocka executable per module: tests/unit/test_<module>.c
find_package(PkgConfig REQUIRED)
pkg_check_modules(CMOCKA REQUIRED IMPORTED_TARGET cmocka)

# fja_unit_test(<module> LIBS <libs...>)
function(fja_unit_test module)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(test_${module} test_${module}.c)
  target_link_libraries(test_${module} PRIVATE ${ARG_LIBS} PkgConfig::CMOCKA m)
  fja_warnings(test_${module})
  add_test(NAME unit.${module} COMMAND test_${module})
  set_tests_properties(unit.${module} PROPERTIES LABELS unit)
endfunction()

include(control.cmake)
include(app.cmake)
include(board.cmake)
include(canopen.cmake)
include(vdrive.cmake)

# The CiA 402 sensing/actuation part (hal/cia402/) against the virtual drive's core.
fja_unit_test(hal_cia402 LIBS fja_hal_cia402 fja_vd402)
# One fja_node joint served by a CiA 402 drive (tools/node, hal/cia402) against the same core.
fja_unit_test(node_joint_cia402 LIBS fja_node_joint fja_vd402)
