# caligo::setup: a pipeline set up from a user's settings (text with units, options named as the
# command line spells them): scenes from every source, threshold, conditions, eye, channels.
# Above the scene sources (core's TOML, airports' apt.dat) so that the command line, Python and
# test matrices read a setting one way.
add_library(caligo_setup src/settings.cpp src/pipeline_setup.cpp src/frame_attributes.cpp
  src/run_settings.cpp src/display_settings.cpp)
add_library(caligo::setup ALIAS caligo_setup)
target_include_directories(caligo_setup PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(caligo_setup
  PUBLIC caligo::core caligo::raster caligo::host
  PRIVATE caligo::airports $<BUILD_INTERFACE:caligo::warnings>)
