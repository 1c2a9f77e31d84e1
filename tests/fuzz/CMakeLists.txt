# Fuzz targets for every parser. With CALIGO_FUZZ (clang) each becomes a libFuzzer binary;
# in every other build the same entry point replays the corpus in tests/fuzz/corpus/<target>/
# as a regression test, so a crash once found stays fixed.
set(CALIGO_FUZZ_TARGETS fuzz_units fuzz_threshold_calibration fuzz_time fuzz_scene fuzz_display)

foreach(target IN LISTS CALIGO_FUZZ_TARGETS)
  if(CALIGO_FUZZ)
    add_executable(${target} ${target}.cpp)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
    add_test(NAME fuzz.${target}.short
             COMMAND ${target} -runs=200000 -max_len=4096
                     ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target})
  else()
    add_executable(${target} ${target}.cpp replay_main.cpp)
    add_test(NAME fuzz.${target}.replay
             COMMAND ${target} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target})
  endif()
  target_link_libraries(${target} PRIVATE caligo::core caligo::raster caligo::warnings)
endforeach()
