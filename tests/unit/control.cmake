# Unit tests of the control core (firmware/control).
fja_unit_test(filter LIBS fja_control)
fja_unit_test(design LIBS fja_control)
fja_unit_test(ctrl LIBS fja_control)
