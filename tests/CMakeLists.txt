find_package(GTest REQUIRED)
include(GoogleTest)

# One GoogleTest executable per module; every TEST is registered with CTest on its own.
add_executable(caligo_core_tests
  core/atmosphere_test.cpp
  core/display_mapping_test.cpp
  core/light_overrides_test.cpp
  core/approach_test.cpp
  core/colour_test.cpp
  core/fog_profile_test.cpp
  core/dusk_test.cpp
  core/ephemeris_test.cpp
  core/illumination_test.cpp
  core/instrument_test.cpp
  core/lightpoint_test.cpp
  core/scene_test.cpp
  core/scheduler_test.cpp
  core/threshold_test.cpp
  core/time_test.cpp
  core/units_test.cpp
  core/results_test.cpp
)
target_link_libraries(caligo_core_tests PRIVATE caligo::core GTest::gtest_main caligo::warnings)
target_compile_definitions(caligo_core_tests PRIVATE
  CALIGO_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
gtest_discover_tests(caligo_core_tests DISCOVERY_TIMEOUT 60)

add_executable(caligo_raster_tests
  raster/display_test.cpp
  raster/dither_test.cpp
  raster/framebuffer_test.cpp
  raster/light_target_test.cpp
  raster/surfaces_test.cpp
  raster/renderer_test.cpp
  raster/image_io_test.cpp
)
target_link_libraries(caligo_raster_tests PRIVATE caligo::raster GTest::gtest_main caligo::warnings)
gtest_discover_tests(caligo_raster_tests DISCOVERY_TIMEOUT 60)

add_executable(caligo_calligraphic_tests
  calligraphic/projector_test.cpp
  calligraphic/ordering_test.cpp
  calligraphic/display_list_test.cpp
  calligraphic/ilda_test.cpp
  calligraphic/dac_test.cpp
)
target_link_libraries(caligo_calligraphic_tests PRIVATE caligo::calligraphic caligo::raster caligo::firmware
                      GTest::gtest_main caligo::warnings)
target_compile_definitions(caligo_calligraphic_tests PRIVATE
  CALIGO_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
gtest_discover_tests(caligo_calligraphic_tests DISCOVERY_TIMEOUT 60)

add_executable(caligo_protocol_tests
  protocol/codec_test.cpp
  protocol/intensity_code_test.cpp
  protocol/can_test.cpp
  protocol/cigi_test.cpp
  protocol/transport_test.cpp
  protocol/ether_dream_test.cpp
  protocol/helios_test.cpp
)
target_link_libraries(caligo_protocol_tests PRIVATE caligo::protocol GTest::gtest_main
                      caligo::warnings)
gtest_discover_tests(caligo_protocol_tests DISCOVERY_TIMEOUT 60)

add_executable(caligo_firmware_tests firmware/firmware_test.cpp firmware/ether_dream_dac_test.cpp
                                     firmware/helios_dac_test.cpp)
# The test replaces the global operator new with a counting one over malloc (and delete over
# free), which GCC's pairing check cannot see through.
set_source_files_properties(firmware/firmware_test.cpp PROPERTIES
  COMPILE_OPTIONS "$<$<CXX_COMPILER_ID:GNU>:-Wno-mismatched-new-delete>")
target_link_libraries(caligo_firmware_tests PRIVATE caligo::firmware GTest::gtest_main
                      caligo::warnings)
gtest_discover_tests(caligo_firmware_tests DISCOVERY_TIMEOUT 60)

# The DBC file against a real DBC reader (Debian's python3-canmatrix, for the system Python).
add_executable(caligo_can_vectors protocol/can_vectors.cpp)
target_link_libraries(caligo_can_vectors PRIVATE caligo::protocol caligo::warnings)
find_program(SYSTEM_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(SYSTEM_PYTHON3)
  add_test(NAME protocol.dbc_canmatrix
           COMMAND ${SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/protocol/dbc_check.py
                   ${PROJECT_SOURCE_DIR}/protocol/caligo.dbc $<TARGET_FILE:caligo_can_vectors>)
  set_tests_properties(protocol.dbc_canmatrix PROPERTIES SKIP_RETURN_CODE 77)
endif()

add_subdirectory(cli)
add_subdirectory(fuzz)

# The code follows the root .clang-format.
# (In the plain build only: the sources' format does not depend on the build.)
find_program(CLANG_FORMAT clang-format)
if(CLANG_FORMAT AND NOT CALIGO_SANITIZE AND NOT CALIGO_FUZZ)
  add_test(NAME style.clang_format
           COMMAND ${CMAKE_COMMAND} -E env CLANG_FORMAT=${CLANG_FORMAT}
                   bash ${CMAKE_CURRENT_SOURCE_DIR}/check_format.sh
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endif()

# The libusb transport against the firmware behind a umockdev-emulated USB device: the whole
# executable runs under umockdev-wrapper (its LD_PRELOAD routes the device's ioctls to the
# emulation). ASan must then tolerate a preloaded library ahead of its runtime.
add_executable(caligo_usb_tests firmware/usb_test.cpp firmware/helios_usb_test.cpp)
target_link_libraries(caligo_usb_tests PRIVATE caligo::firmware_usb caligo::protocol caligo::host
                      GTest::gtest_main caligo::warnings)
find_program(UMOCKDEV_WRAPPER umockdev-wrapper)
if(UMOCKDEV_WRAPPER)
  add_test(NAME firmware.usb_umockdev COMMAND ${UMOCKDEV_WRAPPER} $<TARGET_FILE:caligo_usb_tests>)
  set_tests_properties(firmware.usb_umockdev PROPERTIES TIMEOUT 120
    ENVIRONMENT "ASAN_OPTIONS=verify_asan_link_order=0:detect_leaks=0")
else()
  add_test(NAME firmware.usb_umockdev COMMAND $<TARGET_FILE:caligo_usb_tests>)
endif()

add_executable(caligo_emulator_tests
  emulator/display_emulation_test.cpp
  emulator/portable_calibration_test.cpp
  emulator/verifier_test.cpp
  emulator/colour_verification_test.cpp
  emulator/qtg_run_test.cpp
  emulator/dac_emulation_test.cpp
)
target_link_libraries(caligo_emulator_tests PRIVATE caligo::emulator GTest::gtest_main caligo::warnings)
target_compile_definitions(caligo_emulator_tests PRIVATE
  CALIGO_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
gtest_discover_tests(caligo_emulator_tests DISCOVERY_TIMEOUT 60)

# caligo as another project uses it: install, then build and run examples/emulate-in-tests against
# the installed package (CMake and pkg-config). Sanitized and fuzzing builds install instrumented
# libraries that a plain consumer cannot link, so it runs in the plain builds only.
if(NOT CALIGO_SANITIZE AND NOT CALIGO_FUZZ)
  add_test(NAME install.consumer
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/consumer.sh ${PROJECT_BINARY_DIR}
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/install_consumer)
  set_tests_properties(install.consumer PROPERTIES TIMEOUT 600)
endif()

add_executable(caligo_host_tests
  host/host_test.cpp
  host/timeline_test.cpp
  host/image_generator_test.cpp
  host/projector_link_test.cpp
  host/colour_session_test.cpp
  host/ether_dream_link_test.cpp
  host/frame_loop_test.cpp
  host/link_factory_test.cpp
)
target_link_libraries(caligo_host_tests PRIVATE caligo::host caligo::firmware caligo::emulator
  GTest::gtest_main
  caligo::warnings)
target_compile_definitions(caligo_host_tests PRIVATE CALIGO_EXE="$<TARGET_FILE:caligo>")
add_dependencies(caligo_host_tests caligo)
gtest_discover_tests(caligo_host_tests DISCOVERY_TIMEOUT 60)

# The scene's WGS-84 frame against GeographicLib's own and published values.
add_executable(caligo_geodesy_tests geodesy/geodesy_test.cpp)
target_link_libraries(caligo_geodesy_tests PRIVATE caligo::geodesy GTest::gtest_main caligo::warnings)
gtest_discover_tests(caligo_geodesy_tests DISCOVERY_TIMEOUT 60)

# Real airports: the apt.dat reader against the fixtures, and its airports as scenes.
add_executable(caligo_airports_tests airports/apt_dat_test.cpp)
find_package(ZLIB REQUIRED)
target_link_libraries(caligo_airports_tests PRIVATE caligo::airports ZLIB::ZLIB
                      GTest::gtest_main caligo::warnings)
target_compile_definitions(caligo_airports_tests PRIVATE
  CALIGO_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
gtest_discover_tests(caligo_airports_tests DISCOVERY_TIMEOUT 60)

# A pipeline from a user's settings (caligo::setup).
add_executable(caligo_setup_tests setup/setup_test.cpp)
target_link_libraries(caligo_setup_tests PRIVATE caligo::setup GTest::gtest_main caligo::warnings)
target_compile_definitions(caligo_setup_tests PRIVATE
  CALIGO_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
gtest_discover_tests(caligo_setup_tests DISCOVERY_TIMEOUT 60)

# The viewer: the GPU raster path against the CPU path, and the script parser. The GPU tests run
# in a hidden GLFW window on an X server of their own (xvfb-run, Mesa's llvmpipe).
add_executable(caligo_viewer_tests
  viewer/gpu_raster_test.cpp
  viewer/script_test.cpp
)
find_package(OpenGL REQUIRED)
target_link_libraries(caligo_viewer_tests PRIVATE caligo::viewer caligo::emulator OpenGL::GL
                      GTest::gtest_main caligo::warnings)
target_compile_definitions(caligo_viewer_tests PRIVATE
  CALIGO_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
find_program(XVFB_RUN xvfb-run)
if(XVFB_RUN)
  add_test(NAME viewer.gpu_and_script COMMAND ${XVFB_RUN} -a -s "-screen 0 1920x1200x24"
           $<TARGET_FILE:caligo_viewer_tests>)
else()
  # No X server to run on: the test fails (the test command installs xvfb).
  add_test(NAME viewer.gpu_and_script COMMAND ${CMAKE_COMMAND} -E false)
endif()
# COST: the longest tests start first, so that no long one is left alone at the end of a
# parallel run (a clean clone has no timings of its own for CTest to order by).
set_tests_properties(viewer.gpu_and_script PROPERTIES TIMEOUT 900 COST 1000
  ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
