# Tests on a real Linux CAN stack: Debian's kernel under qemu-system-x86_64
# (TCG), two emulated SJA1000 controllers (kvaser_pci) on one virtual bus,
# the guest running the programs of this build from the host's root.
#
# qemu.image builds (once; cached in ${FJA_QEMU_CACHE}) the kernel and the
# initramfs; every scenario requires it, so when the kernel package cannot
# be had qemu.image fails with the reason and the scenarios do not run
# (ctest counts them as failed).  The target `qemu_image` does the same
# step by hand.
set(FJA_QEMU_CACHE ${CMAKE_BINARY_DIR}/qemu-cache CACHE PATH "kernel and initramfs of the qemu tests")
set(_qemu ${PROJECT_SOURCE_DIR}/tools/qemu)
add_custom_target(qemu_image COMMAND ${_qemu}/build_image.sh ${FJA_QEMU_CACHE} VERBATIM)

add_test(NAME qemu.image COMMAND ${_qemu}/build_image.sh ${FJA_QEMU_CACHE})
set_tests_properties(qemu.image PROPERTIES LABELS qemu FIXTURES_SETUP qemu_image TIMEOUT 600)

foreach(scenario lockstep_p1 lockstep_p3 three_joints delay_measured status_decode host_tool calibrate
                 fault_vdrive_killed fault_node_killed fault_iface_down fault_node_conflict
                 foreign_frames python_stream python_host python_view cia402_one_bus)
  add_test(NAME qemu.${scenario}
           COMMAND ${_qemu}/run_in_qemu.sh ${FJA_QEMU_CACHE}
                   ${CMAKE_CURRENT_BINARY_DIR}/${scenario}
                   ${CMAKE_CURRENT_SOURCE_DIR}/${scenario}.sh
                   ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR})
  set_tests_properties(qemu.${scenario} PROPERTIES
    LABELS qemu FIXTURES_REQUIRED qemu_image TIMEOUT 700
    FAIL_REGULAR_EXPRESSION "FAIL: ")
  if(scenario MATCHES "^python_|^foreign_frames")
    # Python (and matplotlib) in the emulated guest: more time than the
    # others.  The interpreter's start (exec, imports read over 9p) beside
    # the node and the drive must not hold the guest's one CPU in the
    # kernel for the three ticks that make an encoder stale: a PREEMPT
    # kernel, as cia402_one_bus.  Without it qemu.python_host once latched
    # ENC_MOTOR and ENC_JOINT during the script's start on a loaded host.
    set_tests_properties(qemu.${scenario} PROPERTIES TIMEOUT 1300
                         ENVIRONMENT "FJA_QEMU_APPEND=preempt=full;FJA_QEMU_TIMEOUT_S=1200")
  endif()
  if(scenario STREQUAL "cia402_one_bus")
    # Seven real-time programs in the guest's one CPU: a program started
    # beside them (fja_can) must not hold it in the kernel for a millisecond.
    # Its set-up (many fja_can runs in the emulated guest) takes minutes.
    set_tests_properties(qemu.${scenario} PROPERTIES TIMEOUT 1300
                         ENVIRONMENT "FJA_QEMU_APPEND=preempt=full;FJA_QEMU_TIMEOUT_S=1200")
  endif()
  if(scenario MATCHES "^lockstep|^three_joints")
    # Lock-step runs keep no time: plain TCG, which is faster than -icount.
    set_tests_properties(qemu.${scenario} PROPERTIES ENVIRONMENT "FJA_QEMU_ICOUNT=")
  endif()
endforeach()
# CiA 402 over the second virtual bus (FJA_QEMU_BUSES=2: can2 and can3 beside
# can0 and can1): the node's drive bus apart from its command bus.
foreach(scenario cia402_boot cia402_refusals cia402_fault_emcy cia402_fault_heartbeat
                 cia402_fault_state cia402_fault_tpdo cia402_fault_nmt_stop)
  add_test(NAME qemu.${scenario}
           COMMAND ${_qemu}/run_in_qemu.sh ${FJA_QEMU_CACHE}
                   ${CMAKE_CURRENT_BINARY_DIR}/${scenario}
                   ${CMAKE_CURRENT_SOURCE_DIR}/${scenario}.sh
                   ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR})
  set_tests_properties(qemu.${scenario} PROPERTIES
    LABELS qemu FIXTURES_REQUIRED qemu_image TIMEOUT 700
    FAIL_REGULAR_EXPRESSION "FAIL: " ENVIRONMENT "FJA_QEMU_BUSES=2")
endforeach()
# Lock-step, with the guest clock of -icount like the real-time scenarios
# (under plain TCG one run's start-up did not finish within the drive's 20 s;
# not yet understood).
add_test(NAME qemu.cia402_lockstep
         COMMAND ${_qemu}/run_in_qemu.sh ${FJA_QEMU_CACHE}
                 ${CMAKE_CURRENT_BINARY_DIR}/cia402_lockstep
                 ${CMAKE_CURRENT_SOURCE_DIR}/cia402_lockstep.sh
                 ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(qemu.cia402_lockstep PROPERTIES
  LABELS qemu FIXTURES_REQUIRED qemu_image TIMEOUT 700
  FAIL_REGULAR_EXPRESSION "FAIL: " ENVIRONMENT "FJA_QEMU_BUSES=2")
# fja_can calibrate end to end: the drive with a bare link (--human free)
# and a joint-encoder error of 3 counts at 1/rev, 1.5 at 2/rev; the refusals
# (a bad error value, broadcast, too fast: exit 2; not a bench joint, and in
# TORQUE: ERROR frame, exit 7); a run at 1 rad/s over one revolution: done,
# harmonics 1 and 2 within 0.1 counts of the simulated ones, the fit staged,
# saved and loaded at the next start.
