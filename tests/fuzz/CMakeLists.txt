# libFuzzer targets (clang, ASan+UBSan): configured only in a tree built with
# FJA_FUZZ=ON (the `fuzz` preset, build/fuzz; tests/build/fuzz.sh runs them
# short, tools/bench/fuzz_long.sh long).  Corpus seeds: corpus/<target>/.
if(NOT FJA_FUZZ)
  return()
endif()

function(fja_fuzz_target name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(fuzz_${name} fuzz_${name}.c)
  target_link_libraries(fuzz_${name} PRIVATE ${ARG_LIBS} m)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  fja_warnings(fuzz_${name})
endfunction()

fja_fuzz_target(can_app LIBS fja_app fja_hal_fake)
fja_fuzz_target(params LIBS fja_app)
fja_fuzz_target(sim_params LIBS fja_sim_core)
