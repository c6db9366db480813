# The host plant simulator's HAL backend: fja_hal.h against host_sim's plant.
add_library(fja_hal_sim STATIC fja_hal_sim.c)
target_include_directories(fja_hal_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# fja_sim_plant: the plant model (host_sim/plant/, added before hal/).
target_link_libraries(fja_hal_sim PUBLIC fja_hal_api fja_sim_plant m)
fja_warnings(fja_hal_sim)
