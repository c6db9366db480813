# SPDX-License-Identifier: Apache-2.0
# Unit tests of the control core (firmware/control).
fja_unit_test(err LIBS fja_control)
fja_unit_test(quant LIBS fja_common)
fja_unit_test(filter LIBS fja_control)
fja_unit_test(design LIBS fja_control)
fja_unit_test(ctrl LIBS fja_control)
fja_unit_test(sensor_mon LIBS fja_control)
fja_unit_test(osc_mon LIBS fja_control)

# The filters' reference responses come from the design tool (double
# precision, its own discretisation: tools/design), generated at build time
# for the default parameters, never written by hand.
set(_ref ${CMAKE_CURRENT_BINARY_DIR}/filter_reference.csv)
add_custom_command(OUTPUT ${_ref}
  COMMAND fja_design --responses > ${_ref}
  DEPENDS fja_design
  COMMENT "Reference filter responses from fja_design")
add_custom_target(filter_reference DEPENDS ${_ref})
add_dependencies(test_filter filter_reference)
set_tests_properties(unit.filter PROPERTIES ENVIRONMENT FJA_FILTER_REFERENCE=${_ref})
