# All tests run through ctest.  Labels: unit, integration (closed loop against
# the plant simulator; one label per protocol as well), build (cross build,
# sanitizers, static analysis), cli (every tool's command line), qemu (a real
# Linux CAN stack in a QEMU-booted Debian kernel), protocol (the DBC against
# the C definitions), pil (the firmware image on the emulated STM32F405:
# processor-in-the-loop runs and the cost report), python (the Python package's
# pytest suite; labelled protocol too).
add_subdirectory(unit)
add_subdirectory(integration)
add_subdirectory(build)
add_subdirectory(ident)
add_subdirectory(design)
add_subdirectory(cli)
add_subdirectory(fuzz)
add_subdirectory(qemu)
add_subdirectory(protocol)
add_subdirectory(python)
add_subdirectory(pil)
add_subdirectory(canopen)
