# The hardware contract (include/fja_hal.h) and one static library per backend.
add_library(fja_hal_api INTERFACE)
target_include_directories(fja_hal_api INTERFACE include)
target_link_libraries(fja_hal_api INTERFACE fja_common)

add_subdirectory(common)
add_subdirectory(pil)
add_subdirectory(stm32f405)
add_subdirectory(cia402) # pure: the Linux node and the CiA 402 board image
if(NOT CMAKE_CROSSCOMPILING)
  add_subdirectory(sim)
  add_subdirectory(fake)
  add_subdirectory(drive)
  add_subdirectory(socketcan)
endif()
