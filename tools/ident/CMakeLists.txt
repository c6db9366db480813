# System identification: the grounded-joint experiment on the
# simulator and the least-squares fit of I_M, C_M, F_c, k.
#
#   fja_ident_fitlib  the fit (C++17, Eigen): CSV reader, regression, report
#   fja_ident_fit     LOG.csv [--out PARAMS]: fit, print, write a parameter file
#   fja_ident_run     the experiment on the simulated actuator -> LOG.csv
enable_language(CXX)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

add_library(fja_ident_fitlib STATIC ident_fit.cpp)
target_include_directories(fja_ident_fitlib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fja_ident_fitlib PUBLIC Eigen3::Eigen PRIVATE fja_common)
target_compile_features(fja_ident_fitlib PUBLIC cxx_std_17)
set_target_properties(fja_ident_fitlib PROPERTIES CXX_EXTENSIONS OFF)
target_compile_options(fja_ident_fitlib PRIVATE -Wall -Wextra -Werror -Wshadow)

add_executable(fja_ident_fit fja_ident_fit.cpp)
target_link_libraries(fja_ident_fit PRIVATE fja_ident_fitlib)
target_compile_options(fja_ident_fit PRIVATE -Wall -Wextra -Werror -Wshadow)

add_executable(fja_ident_run fja_ident_run.c)
target_link_libraries(fja_ident_run PRIVATE fja_sim_core)
fja_warnings(fja_ident_run)
