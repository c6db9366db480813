# docs/fja.dbc against the C frame encoders: ids, lengths, field positions, scales.
add_executable(dbc_frames dbc_frames.c)
target_link_libraries(dbc_frames PRIVATE fja_app fja_drive_link)
fja_warnings(dbc_frames)
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME protocol.dbc
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_dbc.py
                 ${PROJECT_SOURCE_DIR}/docs/fja.dbc $<TARGET_FILE:dbc_frames>)
set_tests_properties(protocol.dbc PROPERTIES LABELS unit)
