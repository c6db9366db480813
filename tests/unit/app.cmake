# SPDX-License-Identifier: Apache-2.0
# The application step against the recording HAL fake, and the CAN protocol.
fja_unit_test(app LIBS fja_app fja_hal_fake)
# The encoder front end on its own.
fja_unit_test(enc LIBS fja_app)
# The exact spring deflection from the two counts.
fja_unit_test(defl LIBS fja_app)
# The joint encoder's periodic-error calibration: table, front end, fit.
fja_unit_test(cal LIBS fja_app)
fja_unit_test(can_proto LIBS fja_app fja_drive_link)
# The composed HAL contract (dispatchers, parts from two backends).
fja_unit_test(hal LIBS fja_hal_fake)
# The parameter store on the host flash model (power cuts).
fja_unit_test(params LIBS fja_app fja_hal_fake)
fja_unit_test(drive_link LIBS fja_drive_link)
fja_unit_test(bus_load LIBS fja_can_bus_load)
fja_unit_test(node_joint LIBS fja_node_joint fja_file_flash)
# The file behind fja_node --params, as a flash.
fja_unit_test(file_flash LIBS fja_file_flash)
# fja_can's parameter table, argument parsing and frames (no CAN interface).
fja_unit_test(fja_can_cli LIBS fja_can_cli fja_app)
