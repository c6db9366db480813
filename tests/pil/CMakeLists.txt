# Processor-in-the-loop, label `pil`: the firmware images of the cross build
# (build.cross_arm, which these tests require as a fixture) on QEMU's
# netduinoplus2 (STM32F405) with -icount.
#
#   pil.p1_p3_p4     tools/pil/fja_pil --short: P1 (ten velocities), P3 on the
#                    grounded joint (2, 4, 8 Hz) and P4, in-process against
#                    PIL; fails when a figure differs by more than the
#                    tolerance or the link breaks
#   pil.cia402_p1    tools/pil/fja_pil402 --p1 --short: the CiA 402 image's
#                    PIL variant (hal/cia402 on the MCU, the virtual drive
#                    and the plant on the host, the bus over the link), P1
#                    (ten velocities and the fit, 0.2 s + 0.2 s windows):
#                    every figure bit-identical to fja_vdrive --in-process's
#                    run; 32000 ticks, 45 s (300 s on a loaded machine)
#   pil.cia402_p3    the same, P3 on the grounded joint at 2, 4, 8 and 16 Hz,
#                    the protocol's own windows; 13750 ticks, 62 s (200 s)
#   pil.cia402_p4    the same, P4 both rows (1 s + 1 s); 4000 ticks, 20 s (35 s)
#   build.arm_tick_path  no double/soft-float helper on the board image's tick path
#   build.arm_stack  the board image's thread stack (static bound of main's
#                    deepest path, the CAN interrupts nested on it) fits in
#                    the stack the linker script reserves, and the
#                    interrupts' static bound, nested as their priorities in
#                    fja_board_hw.h allow, is within its 512 B target
#   build.arm_memory  the board image's project code in flash is at most
#                    32,768 B and its RAM, the reserved stack included, at
#                    most 8,192 B (from its link map)
#   build.arm_stack_catches_deeper  the same check with a deeper function
#                    assumed stored in the CAN part's send member: must find
#                    the tick over its target
#   pil.stop_in_tick  tools/pil/stop_in_tick.py: the board image on QEMU, a
#                    stop for the node received while a tick runs: the
#                    receive interrupt must run after the tick returns (on
#                    its stack frame, the tick counted) and the stop act on
#                    the next tick; about 20 s
#   pil.stop_in_tick_catches_nesting  the same with the CAN interrupts set
#                    above the tick first: must find the tick preempted
#   build.arm_stack_catches_nesting  the same check with the CAN interrupts
#                    assumed above the tick (priorities 0 and 1): must find
#                    the nesting over its target
#   pil.cost_report  tools/pil/cost_report.py: the board image itself run on
#                    QEMU under the gdbstub, instructions per tick of the
#                    interrupt, the application step and the controller
#                    (single-stepped), a cycle estimate, stacks, flash/RAM,
#                    helpers on the tick path.  A report: it fails when a
#                    scenario does not run as described or the image's own
#                    tick count disagrees with the stepped count, not when a
#                    target is missed (docs/compute.md).
#   pil.cost_report_biss19  cost_report.py --joint biss19: the same scenarios
#                    with the 19-bit BiSS-C joint encoder beside the AS5047P,
#                    each on a stored parameter record (fja_pil_record), the
#                    BiSS-C sensor and the SPI modelled; fails when the image
#                    faults, does not run a scenario, or does not decode every
#                    frame the sensor sent as it was sent (no timing figure
#                    asserted)
#   pil.cost_report_biss19_catches_crc  the same, one scenario, the sensor's
#                    CRC broken from the first measured tick: the image must
#                    count every such frame as CRC and latch ENC_JOINT (5), so
#                    that the report fails
#   pil.cost_report_cia402  cost_report.py --cia402-image: the CiA 402 board
#                    image (fja_stm32f405_cia402.elf) itself, a CiA 402 drive
#                    modelled on its bus (tools/pil/cia402_drive.py: NMT,
#                    SDO server, heartbeat, PDOs, the power state machine),
#                    the bxCAN mailboxes holding their frames until the next
#                    tick; zero_torque and torque, 10 ticks each; fails when
#                    the start-up does not end RUNNING, the drive does not
#                    reach operation enabled, or the image does not run in
#                    the mode without a fault (no timing figure asserted)
#   pil.cost_report_cia402_catches_identity  the same, the drive answering a
#                    wrong vendor id (0x1018:1): the image's start-up must end
#                    FAILED with ERR_IDENTITY, so that the report fails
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

foreach(_p p1 p3 p4)
  set(_short --short)
  if(_p STREQUAL p3)
    set(_short)
  endif()
  add_test(NAME pil.cia402_${_p}
    COMMAND fja_pil402 --qemu ${FJA_QEMU_ARM} --image ${_img}/fja_stm32f405_pil402.elf
            --${_p} ${_short})
  set_tests_properties(pil.cia402_${_p} PROPERTIES LABELS pil TIMEOUT 900
                       FIXTURES_REQUIRED fja_arm_images)
endforeach()

add_test(NAME pil.cost_report
  COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/pil/cost_report.py
          --qemu ${FJA_QEMU_ARM} --tools arm-none-eabi-
          --board-image ${_img}/fja_stm32f405.elf)
set_tests_properties(pil.cost_report PROPERTIES LABELS pil TIMEOUT 1200
                     FIXTURES_REQUIRED fja_arm_images)

# The BiSS-C 19-bit joint encoder's cost beside the AS5047P's (tick figures only):
# eight runs of 32 ticks: 15 min on a shared 2-core machine, 27 min at a load of 13.
add_test(NAME pil.cost_report_biss19
  COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/pil/cost_report.py
          --qemu ${FJA_QEMU_ARM} --tools arm-none-eabi-
          --board-image ${_img}/fja_stm32f405.elf --joint biss19
          --record-tool $<TARGET_FILE:fja_pil_record> --ticks 10)
# 10 ticks per scenario, the least that checks a STATUS frame: each scenario
# runs twice (AS5047P, BiSS-C), every tick single-stepped; docs/compute.md's
# figures are the 30-tick run.
set_tests_properties(pil.cost_report_biss19 PROPERTIES LABELS pil TIMEOUT 1800
                     FIXTURES_REQUIRED fja_arm_images)
# A stop received during a tick: taken after the tick, acted on in the next.
add_test(NAME pil.stop_in_tick
  COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/pil/stop_in_tick.py
          --qemu ${FJA_QEMU_ARM} --tools arm-none-eabi-
          --board-image ${_img}/fja_stm32f405.elf)
set_tests_properties(pil.stop_in_tick PROPERTIES LABELS pil TIMEOUT 300
                     FIXTURES_REQUIRED fja_arm_images)
# With the CAN interrupts above the tick the receive interrupt preempts it:
# the check must see that.
add_test(NAME pil.stop_in_tick_catches_nesting
  COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/pil/stop_in_tick.py
          --qemu ${FJA_QEMU_ARM} --tools arm-none-eabi-
          --board-image ${_img}/fja_stm32f405.elf --can-above-tick)
set_tests_properties(pil.stop_in_tick_catches_nesting PROPERTIES LABELS pil TIMEOUT 300
                     PASS_REGULAR_EXPRESSION "nested: the receive interrupt preempted the tick"
                     FIXTURES_REQUIRED fja_arm_images)
# Its frames are checked by the image: a broken CRC on every frame from the
# first measured tick (10 ticks) is counted as CRC each time and faults it.
add_test(NAME pil.cost_report_biss19_catches_crc
  COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/pil/cost_report.py
          --qemu ${FJA_QEMU_ARM} --tools arm-none-eabi-
          --board-image ${_img}/fja_stm32f405.elf --joint biss19
          --record-tool $<TARGET_FILE:fja_pil_record>
          --ticks 10 --scenarios zero_torque --biss-crc-error)
set_tests_properties(pil.cost_report_biss19_catches_crc PROPERTIES LABELS pil TIMEOUT 600
                     PASS_REGULAR_EXPRESSION "FAULT causes \\[5\\].*the image counted OK 2, CRC 10;.*zero_torque did not run in mode 1 without a fault"
                     FIXTURES_REQUIRED fja_arm_images)

# The CiA 402 board image's tick on the image, the drive modelled on the bus:
# every tick single-stepped from the start-up on (about 35 ticks of SDO steps
# and enabling, then 10 counted per scenario).
add_test(NAME pil.cost_report_cia402
  COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/pil/cost_report.py
          --qemu ${FJA_QEMU_ARM} --tools arm-none-eabi-
          --cia402-image ${_img}/fja_stm32f405_cia402.elf --ticks 10)
set_tests_properties(pil.cost_report_cia402 PROPERTIES LABELS pil TIMEOUT 900
                     FIXTURES_REQUIRED fja_arm_images)
# The start-up checks the drive's identity: a drive answering another vendor
# id must leave it FAILED (ERR_IDENTITY at 0x1018:1), and the report must fail.
add_test(NAME pil.cost_report_cia402_catches_identity
  COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/pil/cost_report.py
          --qemu ${FJA_QEMU_ARM} --tools arm-none-eabi-
          --cia402-image ${_img}/fja_stm32f405_cia402.elf --ticks 10
          --scenarios zero_torque --drive-identity-error)
set_tests_properties(pil.cost_report_cia402_catches_identity PROPERTIES LABELS pil TIMEOUT 300
                     PASS_REGULAR_EXPRESSION "start-up FAILED at tick [0-9]+: ERR_IDENTITY \\(0x1018:1, expected 0x[0-9A-F]+, read 0x[0-9A-F]+,"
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

# The board image's project code in flash and its RAM in total (the reserved
# stack included) are within their budgets, from the link map.
add_test(NAME build.arm_memory
  COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/pil/cost_report.py
          --tools arm-none-eabi- --board-image ${_img}/fja_stm32f405.elf --check-memory)
set_tests_properties(build.arm_memory PROPERTIES LABELS build TIMEOUT 120
                     FIXTURES_REQUIRED fja_arm_images)

# The same two checks on the CiA 402 board image (fja_stm32f405_cia402): its
# tick path (the step hooks, hal/cia402, the quantiser) calls no
# double-precision or soft-float helper, and its thread stack with the CAN
# interrupts nested fits.
add_test(NAME build.arm_cia402_tick_path
  COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/pil/cost_report.py
          --tools arm-none-eabi- --board-image ${_img}/fja_stm32f405_cia402.elf --check-tick-path)
set_tests_properties(build.arm_cia402_tick_path PROPERTIES LABELS build TIMEOUT 120
                     FIXTURES_REQUIRED fja_arm_images)
add_test(NAME build.arm_cia402_stack
  COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/pil/cost_report.py
          --tools arm-none-eabi- --board-image ${_img}/fja_stm32f405_cia402.elf --check-stack
          --fit-only)
set_tests_properties(build.arm_cia402_stack PROPERTIES LABELS build TIMEOUT 120
                     FIXTURES_REQUIRED fja_arm_images)
# The indirect calls of that bound reach what the sources store in the member
# they call through: one more function of 200 B in the CAN part's `send`
# (called from the tick's send_outbox) must take the tick over its target.
add_test(NAME build.arm_stack_catches_deeper
  COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/pil/cost_report.py
          --tools arm-none-eabi- --board-image ${_img}/fja_stm32f405.elf --check-stack
          --assume-member send:200)
set_tests_properties(build.arm_stack_catches_deeper PROPERTIES LABELS build TIMEOUT 120
                     PASS_REGULAR_EXPRESSION "interrupt stack [0-9]+ B, the interrupts nested with their frames, target 512 B: SHORT"
                     FIXTURES_REQUIRED fja_arm_images)
# The bound nests the interrupts as their priorities allow: with both CAN
# interrupts above the tick (each preempting the ones below it), the nesting
# of the three must be found over the target.
add_test(NAME build.arm_stack_catches_nesting
  COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/pil/cost_report.py
          --tools arm-none-eabi- --board-image ${_img}/fja_stm32f405.elf --check-stack
          --assume-priorities CAN1_RX0_IRQHandler=0,CAN1_SCE_IRQHandler=1)
set_tests_properties(build.arm_stack_catches_nesting PROPERTIES LABELS build TIMEOUT 120
                     PASS_REGULAR_EXPRESSION "\\(TIM4_IRQHandler < CAN1_SCE_IRQHandler < CAN1_RX0_IRQHandler\\).*interrupt stack [0-9]+ B, the interrupts nested with their frames, target 512 B: SHORT"
                     FIXTURES_REQUIRED fja_arm_images)
