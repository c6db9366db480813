# bench_sim: closed-loop simulation speed (not a test).
add_executable(bench_sim bench_sim.c)
target_link_libraries(bench_sim PRIVATE fja_sim_core)
fja_warnings(bench_sim)

# fja_node's cost per joint-tick (not a test: prints a figure).
add_executable(bench_node bench_node.c)
target_link_libraries(bench_node PRIVATE fja_node_joint fja_sim_core m)
fja_warnings(bench_node)

# The figures of docs/safety.md's frozen-joint argument and its reading
# noise (not a test: prints figures; the entry fails only when the probe
# cannot produce them).  About a minute: label tools, outside the quick loop.
add_executable(fja_frozen_probe frozen_probe.c)
target_link_libraries(fja_frozen_probe PRIVATE fja_sim_core m)
fja_warnings(fja_frozen_probe)
add_test(NAME tools.frozen_probe COMMAND fja_frozen_probe)
set_tests_properties(tools.frozen_probe PROPERTIES LABELS tools TIMEOUT 900)
