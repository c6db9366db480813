# The drive link's controller side: a sensing/actuation part over any CAN port.
add_library(fja_hal_drive STATIC fja_hal_drive.c)
target_include_directories(fja_hal_drive PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fja_hal_drive PUBLIC fja_hal_api fja_app)
fja_warnings(fja_hal_drive)
