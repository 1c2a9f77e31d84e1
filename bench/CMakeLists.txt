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
# Bench-only peer: cv::Tonemap on the same frame, when OpenCV's photo module is installed
# (Debian: libopencv-photo-dev, whose package ships no CMake files: found by header and library
# then). Not a dependency of caligo; without it the comparison is left out.
find_package(OpenCV QUIET COMPONENTS core photo)
if(OpenCV_FOUND)
  set(CALIGO_BENCH_OPENCV_LIBS ${OpenCV_LIBS})
else()
  find_path(CALIGO_OPENCV_INCLUDE_DIR opencv2/photo.hpp PATH_SUFFIXES opencv4)
  find_library(CALIGO_OPENCV_CORE_LIBRARY opencv_core)
  find_library(CALIGO_OPENCV_PHOTO_LIBRARY opencv_photo)
  if(CALIGO_OPENCV_INCLUDE_DIR AND CALIGO_OPENCV_CORE_LIBRARY AND CALIGO_OPENCV_PHOTO_LIBRARY)
    set(CALIGO_BENCH_OPENCV_LIBS ${CALIGO_OPENCV_PHOTO_LIBRARY} ${CALIGO_OPENCV_CORE_LIBRARY})
    target_include_directories(caligo_raster_bench SYSTEM PRIVATE ${CALIGO_OPENCV_INCLUDE_DIR})
  endif()
endif()
if(CALIGO_BENCH_OPENCV_LIBS)
  target_compile_definitions(caligo_raster_bench PRIVATE CALIGO_BENCH_OPENCV=1)
  target_link_libraries(caligo_raster_bench PRIVATE ${CALIGO_BENCH_OPENCV_LIBS})
else()
  message(STATUS "caligo bench: OpenCV's photo module not found; no cv::Tonemap comparison")
endif()

add_executable(caligo_calligraphic_bench calligraphic_bench.cpp)
target_link_libraries(caligo_calligraphic_bench PRIVATE caligo::calligraphic benchmark::benchmark
                                                caligo::warnings)

add_executable(caligo_protocol_bench protocol_bench.cpp)
target_link_libraries(caligo_protocol_bench PRIVATE caligo::protocol caligo::firmware benchmark::benchmark
                                            caligo::warnings)

add_executable(caligo_emulator_bench emulator_bench.cpp)
target_link_libraries(caligo_emulator_bench PRIVATE caligo::emulator benchmark::benchmark
                                            caligo::warnings)

add_executable(caligo_host_bench host_bench.cpp)
target_link_libraries(caligo_host_bench PRIVATE caligo::host benchmark::benchmark caligo::warnings)

add_executable(caligo_cigi_bench cigi_bench.cpp)
target_link_libraries(caligo_cigi_bench PRIVATE caligo::host benchmark::benchmark caligo::warnings)

# The GPU raster path against the CPU path (run under an X server: xvfb-run, or a real display).
add_executable(caligo_viewer_bench viewer_bench.cpp)
target_link_libraries(caligo_viewer_bench PRIVATE caligo::viewer caligo::host benchmark::benchmark
                                                  caligo::warnings)

add_executable(caligo_airports_bench airports_bench.cpp)
find_package(ZLIB REQUIRED)
target_link_libraries(caligo_airports_bench PRIVATE caligo::airports ZLIB::ZLIB benchmark::benchmark
                                                    caligo::warnings)
