# Linux SocketCAN: a CAN port (raw socket) and a CLOCK_MONOTONIC clock.
# libsocketcan (Debian libsocketcan-dev) reads the bus state and bit rate.
find_package(PkgConfig REQUIRED)
pkg_check_modules(SOCKETCAN REQUIRED IMPORTED_TARGET libsocketcan)
add_library(fja_hal_socketcan STATIC fja_hal_socketcan.c)
target_include_directories(fja_hal_socketcan PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fja_hal_socketcan PUBLIC fja_hal_api PRIVATE PkgConfig::SOCKETCAN)
fja_warnings(fja_hal_socketcan)
