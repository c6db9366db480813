# tools/canopen/eds2cfg.py on a small EDS of a CiA 402 drive (data/cst_drive.eds).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME unit.co_eds2cfg
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_eds2cfg.py)
set_tests_properties(unit.co_eds2cfg PROPERTIES LABELS unit)
