# System identification, label `ident`:
#   ident.generator  unit tests of firmware/control/fja_ident (also label unit)
#   ident.fit        the grounded-joint experiment on the simulated reference
#                    actuator, its CSV log and the least-squares fit, against
#                    the targets of the issue (also label integration)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CMOCKA REQUIRED IMPORTED_TARGET cmocka)

add_executable(test_ident test_ident.c)
target_link_libraries(test_ident PRIVATE fja_control PkgConfig::CMOCKA m)
fja_warnings(test_ident)
add_test(NAME ident.generator COMMAND test_ident)
set_tests_properties(ident.generator PROPERTIES LABELS "ident;unit" TIMEOUT 120)

enable_language(CXX)
add_executable(test_ident_fit test_ident_fit.cpp)
target_link_libraries(test_ident_fit PRIVATE fja_ident_fitlib fja_sim_core PkgConfig::CMOCKA m)
target_compile_options(test_ident_fit PRIVATE -Wall -Wextra -Werror -Wshadow)
add_test(NAME ident.fit COMMAND test_ident_fit)
set_tests_properties(ident.fit PROPERTIES LABELS "ident;integration" TIMEOUT 300
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
