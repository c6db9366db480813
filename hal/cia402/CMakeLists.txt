# Sensing and actuation over a CANopen CiA 402 drive in cyclic synchronous
# torque mode: the master of one drive (firmware/canopen) behind the HAL's
# sensing/actuation part, over any CAN port.  Its named faults are causes of
# firmware/common/fja_fault.h.
add_library(fja_hal_cia402 STATIC fja_hal_cia402.c fja_hal_cia402_cfg.c)
target_include_directories(fja_hal_cia402 PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fja_hal_cia402 PUBLIC fja_hal_api fja_canopen PRIVATE fja_hal_link)
fja_warnings(fja_hal_cia402)
