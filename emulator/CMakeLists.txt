add_library(caligo_emulator
  src/dac_emulation.cpp
  src/demo.cpp
  src/display_emulation.cpp
  src/emulator.cpp
  src/frame_files.cpp
  src/qtg.cpp
  src/qtg_matrix.cpp
  src/qtg_run.cpp
  src/report.cpp
  src/results.cpp
  src/verifier.cpp
)
add_library(caligo::emulator ALIAS caligo_emulator)
target_include_directories(caligo_emulator PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(caligo_emulator
  PUBLIC caligo::core caligo::raster caligo::calligraphic caligo::firmware caligo::host caligo::setup
  PRIVATE $<BUILD_INTERFACE:caligo::warnings>)
