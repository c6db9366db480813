# Pieces several backends share: the interrupt-safe CAN frame ring.
add_library(fja_can_ring STATIC fja_can_ring.c)
target_include_directories(fja_can_ring PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                           ${PROJECT_SOURCE_DIR}/hal/include)
target_link_libraries(fja_can_ring PUBLIC fja_common)
fja_warnings(fja_can_ring)
