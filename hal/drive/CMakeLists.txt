# The drive link (this project's own drive protocol, fja_drive_link.h): the
# frame codec, which both ends use (the drive side is tools/vdrive), and the
# controller's side, a sensing/actuation part over any CAN port.
add_library(fja_drive_link STATIC fja_drive_link.c)
target_include_directories(fja_drive_link PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fja_drive_link PUBLIC fja_hal_api)
fja_warnings(fja_drive_link)

add_library(fja_hal_drive STATIC fja_hal_drive.c)
target_include_directories(fja_hal_drive PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fja_hal_drive PUBLIC fja_hal_api fja_drive_link PRIVATE fja_hal_link)
fja_warnings(fja_hal_drive)
