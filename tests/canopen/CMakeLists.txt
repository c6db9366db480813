# tools/canopen/eds2cfg.py on a small EDS of a CiA 402 drive (data/cst_drive.eds).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME unit.co_eds2cfg
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_eds2cfg.py)
set_tests_properties(unit.co_eds2cfg PROPERTIES LABELS unit)

# docs/cia402.eds against the virtual CiA 402 drive's object dictionary
# (vd402_od_dump), and eds2cfg.py accepting it.
add_test(NAME unit.vd402_eds
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_vd402_eds.py
                 $<TARGET_FILE:vd402_od_dump> ${PROJECT_SOURCE_DIR}/docs/cia402.eds)
add_test(NAME unit.vd402_eds2cfg
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_vd402_eds.py --eds2cfg
                 $<TARGET_FILE:vd402_od_dump> ${PROJECT_SOURCE_DIR}/docs/cia402.eds)
set_tests_properties(unit.vd402_eds unit.vd402_eds2cfg PROPERTIES LABELS unit)
