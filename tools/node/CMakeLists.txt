# fja_node: the application as a Linux process, joints on the drive link.
add_library(fja_node_joint STATIC node_joint.c)
target_include_directories(fja_node_joint PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fja_node_joint PUBLIC fja_app fja_hal_drive fja_hal_cia402)
fja_warnings(fja_node_joint)

# The file-backed flash of --params (Linux).
add_library(fja_file_flash STATIC file_flash.c)
target_include_directories(fja_file_flash PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fja_file_flash PUBLIC fja_hal_api)
fja_warnings(fja_file_flash)

add_executable(fja_node fja_node.c)
target_link_libraries(fja_node PRIVATE fja_node_joint fja_file_flash fja_can_cli fja_can_util)
target_compile_definitions(fja_node PRIVATE
  FJA_VERSION_MAJOR=${PROJECT_VERSION_MAJOR}
  FJA_VERSION_MINOR=${PROJECT_VERSION_MINOR}
  FJA_VERSION_PATCH=${PROJECT_VERSION_PATCH})
fja_warnings(fja_node)
