find_package(benchmark REQUIRED)

# Each figure is read as a ratio against a floor measured in the same run (machines are shared).
add_executable(caligo_core_bench core_bench.cpp)
target_link_libraries(caligo_core_bench PRIVATE caligo::core benchmark::benchmark caligo::warnings)

add_executable(caligo_scheduler_bench scheduler_bench.cpp)
target_link_libraries(caligo_scheduler_bench PRIVATE caligo::core benchmark::benchmark
                                                     caligo::warnings)

add_executable(caligo_raster_bench raster_bench.cpp)
target_link_libraries(caligo_raster_bench PRIVATE caligo::raster benchmark::benchmark
                                                  caligo::warnings)

add_executable(caligo_calligraphic_bench calligraphic_bench.cpp)
target_link_libraries(caligo_calligraphic_bench PRIVATE caligo::calligraphic benchmark::benchmark
                                                caligo::warnings)

add_executable(caligo_protocol_bench protocol_bench.cpp)
target_link_libraries(caligo_protocol_bench PRIVATE caligo::protocol caligo::firmware benchmark::benchmark
                                            caligo::warnings)

add_executable(caligo_emulator_bench emulator_bench.cpp)
target_link_libraries(caligo_emulator_bench PRIVATE caligo::emulator benchmark::benchmark
                                            caligo::warnings)
