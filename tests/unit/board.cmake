# SPDX-License-Identifier: Apache-2.0
# The STM32F405 board: register definitions against RM0090, the drivers
# against register-level models (what QEMU does not emulate), the board tick,
# the clock tree, the PIL link.
fja_unit_test(stm32f405_regs LIBS fja_hal_stm32)
fja_unit_test(bxcan LIBS fja_hal_stm32 fja_board fja_hal_fake)
fja_unit_test(stm32_sense LIBS fja_hal_stm32)
fja_unit_test(stm32_biss LIBS fja_hal_stm32)
fja_unit_test(stm32_flash LIBS fja_hal_stm32 fja_app)
fja_unit_test(board LIBS fja_board fja_hal_fake)
fja_unit_test(pil_link LIBS fja_hal_pil)
fja_unit_test(pil402_link LIBS fja_hal_pil)
# The CiA 402 board's composition (fja_board_cia402.c) against the virtual drive's core.
fja_unit_test(board_cia402 LIBS fja_board_cia402 fja_board fja_vd402)
