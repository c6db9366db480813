# Host programs.
add_subdirectory(bench)
add_subdirectory(ident)
add_subdirectory(design)
add_subdirectory(can)
add_subdirectory(vdrive)
add_subdirectory(node)
add_subdirectory(pil)
