# The application step against the recording HAL fake, and the CAN protocol.
fja_unit_test(app LIBS fja_app fja_hal_fake)
# The encoder front end on its own.
fja_unit_test(enc LIBS fja_app)
fja_unit_test(can_proto LIBS fja_app)
# The composed HAL contract (dispatchers, parts from two backends).
fja_unit_test(hal LIBS fja_hal_fake)
# The parameter store on the host flash model (power cuts).
fja_unit_test(params LIBS fja_app fja_hal_fake)
