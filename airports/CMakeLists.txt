add_library(caligo_airports
  src/apt_dat.cpp
  src/airport_scene.cpp
)
add_library(caligo::airports ALIAS caligo_airports)
target_include_directories(caligo_airports PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
# zlib reads apt.dat.gz directly (and plain files through the same calls); caligo::geodesy gives
# WGS-84 to the scene's frame, runway lengths and headings.
find_package(ZLIB REQUIRED)
target_link_libraries(caligo_airports
  PUBLIC caligo::core caligo::geodesy
  PRIVATE ZLIB::ZLIB $<BUILD_INTERFACE:caligo::warnings>)
