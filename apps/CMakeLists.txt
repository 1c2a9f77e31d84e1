add_executable(caligo
  caligo/main.cpp
  caligo/calligraphic_command.cpp
  caligo/cli_support.cpp
  caligo/condition_args.cpp
  caligo/display_command.cpp
  caligo/emulate_commands.cpp
  caligo/projector_commands.cpp
  caligo/render_command.cpp
  caligo/run_command.cpp
  caligo/rvr_command.cpp
  caligo/scene_command.cpp
  caligo/schedule_command.cpp
  caligo/sky_args.cpp
  caligo/sky_command.cpp
)
target_link_libraries(caligo PRIVATE caligo::core caligo::raster caligo::calligraphic caligo::firmware caligo::firmware_usb caligo::host caligo::emulator CLI11::CLI11 nlohmann_json::nlohmann_json
                                     caligo::warnings)
