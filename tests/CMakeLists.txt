# All tests run through ctest.  Labels: unit, integration (closed loop against
# the plant simulator; one label per protocol as well), build (cross build,
# sanitizers, static analysis), cli (every tool's command line).
add_subdirectory(unit)
add_subdirectory(integration)
add_subdirectory(build)
add_subdirectory(ident)
add_subdirectory(design)
add_subdirectory(cli)
add_subdirectory(fuzz)
add_subdirectory(qemu)
add_subdirectory(protocol)
