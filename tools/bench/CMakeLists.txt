# bench_sim: closed-loop simulation speed (not a test).
add_executable(bench_sim bench_sim.c)
target_link_libraries(bench_sim PRIVATE fja_sim_core)
fja_warnings(bench_sim)
