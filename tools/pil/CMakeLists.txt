# pil_host.c: what both runners share (QEMU, the link's bytes, the figures,
# the P1/P3/P4 drivers), compiled into each against its own simulator.
#
# fja_pil: the processor-in-the-loop runner (tests/pil runs it against the
# PIL image built by the cross build).  The protocols are host_sim's own; the
# application entries are wrapped at link time (see fja_pil.c).  --wrap only
# redirects calls between object files, so the runner links its own copy of
# the simulator, the application and the controller built without
# link-time optimisation (which would inline fja_app_step into the loop).
set(_pil_sources)
foreach(lib fja_sim_core fja_sim_plant fja_hal_sim fja_app fja_control)
  get_target_property(_src ${lib} SOURCES)
  get_target_property(_dir ${lib} SOURCE_DIR)
  foreach(s ${_src})
    list(APPEND _pil_sources ${_dir}/${s})
  endforeach()
endforeach()
add_executable(fja_pil fja_pil.c pil_host.c ${_pil_sources}
  ${PROJECT_SOURCE_DIR}/firmware/board/stm32f405/fja_board_params.c)
target_include_directories(fja_pil PRIVATE
  $<TARGET_PROPERTY:fja_sim_core,INCLUDE_DIRECTORIES>
  $<TARGET_PROPERTY:fja_hal_sim,INCLUDE_DIRECTORIES>
  $<TARGET_PROPERTY:fja_app,INCLUDE_DIRECTORIES>
  $<TARGET_PROPERTY:fja_sim_plant,INCLUDE_DIRECTORIES>
  ${PROJECT_SOURCE_DIR}/firmware/board/stm32f405)
target_link_libraries(fja_pil PRIVATE fja_hal_pil m)
set_target_properties(fja_pil PROPERTIES INTERPROCEDURAL_OPTIMIZATION OFF)
target_link_options(fja_pil PRIVATE -Wl,--wrap=fja_app_init -Wl,--wrap=fja_app_command
                    -Wl,--wrap=fja_app_step)
fja_warnings(fja_pil)

# fja_pil402: the CiA 402 image's processor-in-the-loop runner: the virtual
# drive (vd402) and the plant here, hal/cia402 on the MCU, the bus over the
# link; compared with fja_vdrive --in-process's run (no --wrap: both are
# the simulator's remote firmware).
add_executable(fja_pil402 fja_pil402.c pil_host.c)
target_link_libraries(fja_pil402 PRIVATE fja_vdrive_cia402 fja_board_cia402 fja_hal_pil fja_sim_core
                      m)
fja_warnings(fja_pil402)

# fja_pil_record: the parameter record of the board's defaults with a given
# joint encoder (cost_report.py --joint writes it into the emulated
# parameter sector, so the unmodified board image boots on it).
add_executable(fja_pil_record pil_record.c
  ${PROJECT_SOURCE_DIR}/firmware/board/stm32f405/fja_board_params.c)
target_include_directories(fja_pil_record PRIVATE ${PROJECT_SOURCE_DIR}/firmware/board/stm32f405)
target_link_libraries(fja_pil_record PRIVATE fja_app)
fja_warnings(fja_pil_record)
