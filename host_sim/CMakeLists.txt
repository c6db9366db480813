# Host simulation: the plant, the protocols of docs/protocols.md and fja_sim.
#
#   fja_sim_plant  the plant model alone (plant/: double precision, no
#                  firmware, no HAL); the simulator HAL backend (hal/sim)
#                  links it, so it is added before hal/ (top CMakeLists.txt)
#   fja_sim_core   closed loop (plant + hal/sim + the real fja_app) and the
#                  protocols P1-P6 with their reports; fja_sim, the
#                  integration tests and the benchmark all link this
#   fja_sim        the command-line runner

add_library(fja_sim_core STATIC
  sim_params.c
  sim_loop.c
  sim_analysis.c
  sim_proto_util.c
  sim_p1.c
  sim_p2.c
  sim_p3.c
  sim_p4.c
  sim_p5.c
  sim_p6.c
  sim_cal.c
  sim_report.c
  sim_ident.c)
# fja_app before fja_hal_sim: the application's HAL calls resolve against the
# backend that follows it on the link line.
target_include_directories(fja_sim_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fja_sim_core PUBLIC fja_app fja_hal_sim fja_sim_plant m)
fja_warnings(fja_sim_core)

add_executable(fja_sim main.c)
target_link_libraries(fja_sim PRIVATE fja_sim_core)
fja_warnings(fja_sim)
