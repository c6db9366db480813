# Processor-in-the-loop: the link codec (both ends) and the HAL parts it feeds
# on the emulated board.  No hardware includes: builds for host and target.
add_library(fja_hal_pil STATIC fja_pil_link.c fja_hal_pil.c)
target_include_directories(fja_hal_pil PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fja_hal_pil PUBLIC fja_can_ring)
if(NOT CMAKE_CROSSCOMPILING)
  target_link_libraries(fja_hal_pil PUBLIC m)
endif()
fja_warnings(fja_hal_pil)
