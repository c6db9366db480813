# Host programs.
add_subdirectory(bench)
