# Host programs.
add_subdirectory(bench)
add_subdirectory(ident)
add_subdirectory(design)
add_subdirectory(pil)
