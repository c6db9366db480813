# The plant model alone: equation (1) of the paper with friction, load, current
# loop, encoders and the human joint models (double precision).  It knows no
# firmware and no HAL; hal/sim drives it, and the simulation runner above
# (host_sim/) builds on both.
add_library(fja_sim_plant STATIC
  sim_plant.c
  sim_plant_cfg.c
  sim_plant_human.c
  sim_plant_motor.c
  sim_plant_friction.c
  sim_plant_rk4.c
  sim_plant_swing.c
  sim_plant_swing_init.c
  sim_plant_encoders.c
  sim_rng.c)
target_include_directories(fja_sim_plant PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fja_sim_plant PUBLIC fja_common m)
fja_warnings(fja_sim_plant)
