add_library(caligo_raster
  src/display.cpp
  src/dither.cpp
  src/framebuffer.cpp
  src/light_target.cpp
)
add_library(caligo::raster ALIAS caligo_raster)
target_include_directories(caligo_raster PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(caligo_raster
  PUBLIC caligo::core
  PRIVATE caligo::warnings)
