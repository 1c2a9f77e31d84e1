add_library(caligo_host
  src/hybrid_host.cpp
  src/cigi_host.cpp
  src/display_setup.cpp
  src/frame_images.cpp
  src/frame_loop.cpp
  src/image_generator.cpp
  src/ether_dream_link.cpp
  src/helios_link.cpp
  src/link_factory.cpp
  src/projector_link.cpp
  src/results.cpp
  src/timeline.cpp
)
add_library(caligo::host ALIAS caligo_host)
target_include_directories(caligo_host PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(caligo_host
  PUBLIC caligo::core caligo::geodesy caligo::raster caligo::calligraphic caligo::protocol
  PRIVATE $<BUILD_INTERFACE:caligo::warnings>)
