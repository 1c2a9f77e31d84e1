add_library(caligo_raster
  src/display.cpp
  src/dither.cpp
  src/framebuffer.cpp
  src/image_io.cpp
  src/light_target.cpp
  src/renderer.cpp
  src/surfaces.cpp
)
add_library(caligo::raster ALIAS caligo_raster)
target_include_directories(caligo_raster PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
find_package(PNG REQUIRED)
find_package(OpenEXR 3 CONFIG REQUIRED)
target_link_libraries(caligo_raster
  PUBLIC caligo::core
  PRIVATE $<BUILD_INTERFACE:caligo::warnings> PNG::PNG OpenEXR::OpenEXR)
# The per-pixel loops (tone map, toe, dither) vectorise only without errno and trap semantics;
# neither changes a result bit (no fast-math: IEEE operations, no contraction).
set_source_files_properties(src/renderer.cpp src/dither.cpp PROPERTIES
  COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math")

# The surface rays are shaded a row at a time in branch-free loops the compiler vectorises: sqrt
# of a non-negative never sets errno, and no FP exception is looked at, so neither needs to hold
# the loops back (the values are IEEE's either way; -ffp-contract=off still holds).
set_source_files_properties(src/surfaces.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math")
