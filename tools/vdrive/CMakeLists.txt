# fja_vdrive: a virtual dual-encoder drive on SocketCAN, backed by the plant simulator.
add_executable(fja_vdrive fja_vdrive.c)
target_link_libraries(fja_vdrive PRIVATE fja_sim_core fja_can_util fja_drive_link)
fja_warnings(fja_vdrive)
