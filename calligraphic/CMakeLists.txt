add_library(caligo_calligraphic
  src/dac.cpp
  src/display_list.cpp
  src/ilda.cpp
  src/ordering.cpp
  src/ordering_kernels.cpp
  src/projector.cpp
  src/results.cpp
)
add_library(caligo::calligraphic ALIAS caligo_calligraphic)
target_include_directories(caligo_calligraphic PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(caligo_calligraphic
  PUBLIC caligo::core caligo::protocol
  PRIVATE $<BUILD_INTERFACE:caligo::warnings>)
