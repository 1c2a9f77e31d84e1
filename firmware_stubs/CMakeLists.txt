add_library(caligo_firmware
  src/beam_sequencer.cpp
  src/projector_firmware.cpp
)
add_library(caligo::firmware ALIAS caligo_firmware)
target_include_directories(caligo_firmware PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
# Firmware depends on the protocol only, as real firmware would.
target_link_libraries(caligo_firmware PUBLIC caligo::protocol PRIVATE $<BUILD_INTERFACE:caligo::warnings>)
