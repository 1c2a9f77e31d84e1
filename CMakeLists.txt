cmake_minimum_required(VERSION 3.25)
project(caligo VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "RVR-exact hybrid raster/calligraphic flight-simulator visual systems")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(CALIGO_BUILD_TESTS "Build the GoogleTest suites and register them with CTest" ON)
option(CALIGO_BUILD_BENCH "Build the Google Benchmark suites in bench/" ON)
option(CALIGO_SANITIZE "Build everything with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(CALIGO_FUZZ "Build the libFuzzer targets (needs clang)" OFF)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)

# Bit-identical results on every machine: no fused multiply-add contraction (GCC contracts by
# default in C++, and only some CPUs, or some of the scheduler's instruction-set clones, have FMA).
add_compile_options(-ffp-contract=off)
include(CaligoWarnings)

if(CALIGO_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

if(CALIGO_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "CALIGO_FUZZ needs clang (libFuzzer); configure with the 'fuzz' preset")
  endif()
  # Instrument all code for coverage feedback; only the fuzz binaries link libFuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(tomlplusplus REQUIRED)
find_package(glm REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)

add_subdirectory(core)
add_subdirectory(raster)
add_subdirectory(protocol)
add_subdirectory(calligraphic)
add_subdirectory(firmware_stubs)
add_subdirectory(geodesy)
add_subdirectory(host)
add_subdirectory(airports)
add_subdirectory(setup)
add_subdirectory(emulator)
add_subdirectory(viewer)
add_subdirectory(apps)
include(CaligoInstall)

if(CALIGO_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CALIGO_BUILD_BENCH)
  add_subdirectory(bench)
endif()
