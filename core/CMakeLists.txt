add_library(caligo_core
  src/approach.cpp
  src/atmosphere.cpp
  src/colour.cpp
  src/conditions.cpp
  src/display_mapping.cpp
  src/ephemeris.cpp
  src/file_history.cpp
  src/fog_profile.cpp
  src/illumination.cpp
  src/time.cpp
  src/instrument.cpp
  src/instrument_results.cpp
  src/light_overrides.cpp
  src/lightpoint.cpp
  src/result.cpp
  src/scene.cpp
  src/schedule_results.cpp
  src/scheduler.cpp
  src/threshold.cpp
  src/units.cpp
  src/view.cpp
)
add_library(caligo::core ALIAS caligo_core)
target_include_directories(caligo_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(caligo_core
  # toml_reader.hpp is public (other modules read TOML); result.hpp is nlohmann-json's ordered
  # document (every module describes its results in it)
  PUBLIC glm::glm tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json
  PRIVATE $<BUILD_INTERFACE:caligo::warnings>)
target_compile_features(caligo_core PUBLIC cxx_std_20)
# The scheduler's per-light kernel must vectorise: sqrt without the errno path, and compares
# and selects that may be if-converted (neither changes a result: caligo reads no errno and traps
# no floating-point exception).
set_source_files_properties(src/scheduler.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math")
