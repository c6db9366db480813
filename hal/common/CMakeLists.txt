# Pieces several backends share: the interrupt-safe CAN frame ring, the
# current command of the link parts.
add_library(fja_can_ring STATIC fja_can_ring.c)
target_include_directories(fja_can_ring PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                           ${PROJECT_SOURCE_DIR}/hal/include)
target_link_libraries(fja_can_ring PUBLIC fja_common)
fja_warnings(fja_can_ring)

# The current command of a part that passes it on over a link (hal/drive, hal/cia402).
add_library(fja_hal_link STATIC fja_hal_link.c)
target_include_directories(fja_hal_link PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fja_hal_link PUBLIC fja_common)
fja_warnings(fja_hal_link)
