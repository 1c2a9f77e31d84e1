add_library(caligo_core
  src/atmosphere.cpp
  src/ephemeris.cpp
  src/illumination.cpp
  src/time.cpp
  src/instrument.cpp
  src/lightpoint.cpp
  src/threshold.cpp
  src/units.cpp
)
add_library(caligo::core ALIAS caligo_core)
target_include_directories(caligo_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(caligo_core
  PUBLIC glm::glm
  PRIVATE tomlplusplus::tomlplusplus caligo::warnings)
target_compile_features(caligo_core PUBLIC cxx_std_20)
