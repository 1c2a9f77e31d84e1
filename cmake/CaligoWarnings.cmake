# One INTERFACE target carries the project's warning policy; every caligo target links it.
add_library(caligo_warnings INTERFACE)
add_library(caligo::warnings ALIAS caligo_warnings)
target_compile_options(caligo_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion -Werror)
# GCC 12 reports false -Wrestrict errors inside std::string concatenation at -O2/-O3
# (GCC bug 105329, fixed in GCC 13); the warning stays on for other compilers.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(caligo_warnings INTERFACE -Wno-restrict)
endif()
