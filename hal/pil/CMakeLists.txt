# Processor-in-the-loop: the link codecs (both ends) and the HAL parts they
# feed on the emulated board (fja_hal_pil: encoders and current; the CiA 402
# variant's fja_hal_pil402: the board's CAN bus).  No hardware includes:
# builds for host and target.
add_library(fja_hal_pil STATIC fja_pil_link.c fja_hal_pil.c fja_pil402_link.c fja_hal_pil402.c)
target_include_directories(fja_hal_pil PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fja_hal_pil PUBLIC fja_can_ring)
if(NOT CMAKE_CROSSCOMPILING)
  target_link_libraries(fja_hal_pil PUBLIC m)
endif()
fja_warnings(fja_hal_pil)
