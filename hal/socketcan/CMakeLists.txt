# Linux SocketCAN: a CAN port (raw socket) and a CLOCK_MONOTONIC clock.
# libsocketcan (Debian libsocketcan-dev) reads the bus state and the error counters.
find_package(PkgConfig REQUIRED)
pkg_check_modules(SOCKETCAN REQUIRED IMPORTED_TARGET libsocketcan)
add_library(fja_hal_socketcan STATIC fja_hal_socketcan.c)
target_include_directories(fja_hal_socketcan PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fja_hal_socketcan PUBLIC fja_hal_api PRIVATE PkgConfig::SOCKETCAN)
# glibc's GNU feature set (the socket and interface declarations) for this file
# only; defined here rather than in the source, where a macro with a leading
# underscore is a reserved identifier (clang-tidy cert-dcl37-c).
target_compile_definitions(fja_hal_socketcan PRIVATE _GNU_SOURCE)
fja_warnings(fja_hal_socketcan)
