# Processor-in-the-loop, label `pil`: the firmware images of the cross build
# (build.cross_arm, which these tests require as a fixture) on QEMU's
# netduinoplus2 (STM32F405) with -icount.
#
#   pil.p1_p3_p4     tools/pil/fja_pil --short: P1 (ten velocities), P3 on the
#                    grounded joint (2, 4, 8 Hz) and P4, in-process against
#                    PIL; fails when a figure differs by more than the
#                    tolerance or the link breaks
#   build.arm_tick_path  no double/soft-float helper on the board image's tick path
#   build.arm_stack  the board image's thread stack (static bound of main's
#                    deepest path, both CAN interrupts nested on it) fits in
#                    the stack the linker script reserves, and the tick
#                    interrupt's static bound is within its 512 B target
#   build.arm_stack_catches_deeper  the same check with a deeper function
#                    assumed stored in the CAN part's send member: must find
#                    the tick over its target
#   pil.cost_report  tools/pil/cost_report.py: the board image itself run on
#                    QEMU under the gdbstub, instructions per tick of the
#                    interrupt, the application step and the controller
#                    (single-stepped), a cycle estimate, stacks, flash/RAM,
#                    helpers on the tick path.  A report: it fails when a
#                    scenario does not run as described or the image's own
#                    tick count disagrees with the stepped count, not when a
#                    target is missed (docs/compute.md).
find_program(FJA_QEMU_ARM qemu-system-arm)
find_package(Python3 COMPONENTS Interpreter)
# The images of build.cross_arm: the stm32f405 preset's tree.
set(_img ${PROJECT_SOURCE_DIR}/build/stm32f405/firmware/board/stm32f405)
if(NOT FJA_QEMU_ARM OR NOT Python3_FOUND)
  message(STATUS "pil tests: qemu-system-arm or python3 missing (tools/setup.sh installs them)")
  set(FJA_QEMU_ARM qemu-system-arm)
endif()

add_test(NAME pil.p1_p3_p4
  COMMAND fja_pil --qemu ${FJA_QEMU_ARM} --image ${_img}/fja_stm32f405_pil.elf
          --short --p1 --p3 --p4)
set_tests_properties(pil.p1_p3_p4 PROPERTIES LABELS pil TIMEOUT 900
                     FIXTURES_REQUIRED fja_arm_images)

add_test(NAME pil.cost_report
  COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/pil/cost_report.py
          --qemu ${FJA_QEMU_ARM} --tools arm-none-eabi-
          --board-image ${_img}/fja_stm32f405.elf)
set_tests_properties(pil.cost_report PROPERTIES LABELS pil TIMEOUT 1200
                     FIXTURES_REQUIRED fja_arm_images)

# The board image's tick path (interrupt handlers and HAL parts, static call
# graph of the linked image) calls no double-precision or soft-float helper.
add_test(NAME build.arm_tick_path
  COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/pil/cost_report.py
          --tools arm-none-eabi- --board-image ${_img}/fja_stm32f405.elf --check-tick-path)
set_tests_properties(build.arm_tick_path PROPERTIES LABELS build TIMEOUT 120
                     FIXTURES_REQUIRED fja_arm_images)

# The board image's deepest thread path (the boot's parameter load, a save)
# with the CAN interrupts nested on it fits in its reserved stack (static
# bound from the linked image's frames and call graph).
add_test(NAME build.arm_stack
  COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/pil/cost_report.py
          --tools arm-none-eabi- --board-image ${_img}/fja_stm32f405.elf --check-stack)
set_tests_properties(build.arm_stack PROPERTIES LABELS build TIMEOUT 120
                     FIXTURES_REQUIRED fja_arm_images)

# The indirect calls of that bound reach what the sources store in the member
# they call through: one more function of 200 B in the CAN part's `send`
# (called from the tick's send_outbox) must take the tick over its target.
add_test(NAME build.arm_stack_catches_deeper
  COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/pil/cost_report.py
          --tools arm-none-eabi- --board-image ${_img}/fja_stm32f405.elf --check-stack
          --assume-member send:200)
set_tests_properties(build.arm_stack_catches_deeper PROPERTIES LABELS build TIMEOUT 120
                     PASS_REGULAR_EXPRESSION "tick interrupt [0-9]+ B with its frame, target 512 B: SHORT"
                     FIXTURES_REQUIRED fja_arm_images)
