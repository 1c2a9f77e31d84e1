# caligo::geodesy: WGS-84 and the scene's east-north-up frame (GeographicLib), below every scene
# source (airports/, the CIGI image generator and host in host/).
add_library(caligo_geodesy src/geodesy.cpp src/scene_info.cpp)
add_library(caligo::geodesy ALIAS caligo_geodesy)
target_include_directories(caligo_geodesy PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(caligo_geodesy
  PUBLIC caligo::core
  PRIVATE $<BUILD_INTERFACE:caligo::warnings>)
# GeographicLib (Debian's libgeographiclib-dev, by its pkg-config file).
find_package(PkgConfig REQUIRED)
pkg_check_modules(GEOGRAPHICLIB REQUIRED IMPORTED_TARGET geographiclib)
target_link_libraries(caligo_geodesy PRIVATE PkgConfig::GEOGRAPHICLIB)
