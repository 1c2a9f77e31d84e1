# A consumer of the installed caligo package: another project's test suite that emulates a
# hybrid display. Configure with the install prefix on CMAKE_PREFIX_PATH:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=/usr/local && cmake --build build && ctest --test-dir build
cmake_minimum_required(VERSION 3.25)
project(emulate_in_tests LANGUAGES CXX)

find_package(caligo 0.1 REQUIRED)
find_package(GTest REQUIRED)

add_executable(hybrid_display_test hybrid_display_test.cpp)
target_link_libraries(hybrid_display_test PRIVATE caligo::emulator GTest::gtest_main)
target_compile_features(hybrid_display_test PRIVATE cxx_std_20)

enable_testing()
add_test(NAME hybrid_display COMMAND hybrid_display_test)
