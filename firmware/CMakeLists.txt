# The control core: pure C, float32, no hardware includes, no allocation.
add_library(fja_control STATIC
  control/fja_filter.c
  control/fja_design.c
  control/fja_ctrl.c
  control/fja_defaults.c
  control/fja_ident.c)
target_include_directories(fja_control PUBLIC control)
fja_warnings(fja_control)
if(NOT CMAKE_CROSSCOMPILING)
  target_link_libraries(fja_control PUBLIC m)
endif()

# The application step the 1 kHz interrupt calls; talks to the world only
# through hal/include/fja_hal.h.
add_library(fja_app STATIC
  app/fja_app.c
  app/fja_app_cmd.c
  app/fja_app_sup.c
  app/fja_params.c
  app/fja_enc.c
  app/fja_can_proto.c)
target_include_directories(fja_app PUBLIC app ${PROJECT_SOURCE_DIR}/hal/include)
target_link_libraries(fja_app PUBLIC fja_control)
fja_warnings(fja_app)
