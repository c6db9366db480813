# A recording fake of the HAL contract, for unit tests of the application
# step (tests/unit/test_app.c).  Host only.
add_library(fja_hal_fake STATIC fja_hal_fake.c fja_flash_model.c)
target_include_directories(fja_hal_fake PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fja_hal_fake PUBLIC fja_hal_api m)
fja_warnings(fja_hal_fake)
