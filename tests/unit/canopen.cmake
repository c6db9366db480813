# SPDX-License-Identifier: Apache-2.0
# The CANopen master subset (firmware/canopen/), one executable per part, on
# recorded byte sequences.
fja_unit_test(co_nmt LIBS fja_canopen)
fja_unit_test(co_sdo LIBS fja_canopen)
fja_unit_test(co_sync LIBS fja_canopen)
fja_unit_test(co_hb LIBS fja_canopen)
fja_unit_test(co_emcy LIBS fja_canopen)
fja_unit_test(co_402 LIBS fja_canopen)
