# fja_design: the host design and analysis tool (C++17, Eigen, double
# precision).  It reads the simulator's parameter file (host_sim/sim_params.h)
# through fja_sim_core, so the tool, the simulator and the firmware share one
# format and one set of defaults.
#
#   fja_design_model  the model library (Riccati, ZOH, filters, the loop, the
#                     per-class design search); tests/design links it
#   fja_design        the command-line report
enable_language(CXX)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

# C++ flags of our own: cmake/warnings.cmake's set has C-only flags.
function(fja_cxx_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Werror -Wshadow)
  set_target_properties(${target} PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON
                                             CXX_EXTENSIONS OFF)
endfunction()

add_library(fja_design_model STATIC
  fja_design_model.cpp
  fja_design_analysis.cpp
  fja_design_classes.cpp)
target_include_directories(fja_design_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fja_design_model PUBLIC Eigen3::Eigen fja_sim_core fja_control)
fja_cxx_warnings(fja_design_model)

add_executable(fja_design fja_design_main.cpp)
target_link_libraries(fja_design PRIVATE fja_design_model)
fja_cxx_warnings(fja_design)
