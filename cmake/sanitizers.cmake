# FJA_SANITIZE=ON builds every target of the (host) tree with AddressSanitizer
# and UndefinedBehaviorSanitizer; any report aborts the program, so a test that
# triggers one fails.  Used by the `asan` preset and the build.sanitizers test.
option(FJA_SANITIZE "Build with -fsanitize=address,undefined (host only)" OFF)

if(FJA_SANITIZE)
  if(CMAKE_CROSSCOMPILING)
    message(FATAL_ERROR "FJA_SANITIZE is for host builds; the cross build has no sanitizer runtime")
  endif()
  set(FJA_SANITIZE_FLAGS
    -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_compile_options(${FJA_SANITIZE_FLAGS})
  add_link_options(${FJA_SANITIZE_FLAGS})
endif()
