// The subcommands of `caligo`, each registered on the application by one function (main.cpp).
#pragma once

#include <CLI/CLI.hpp>

namespace caligo::cli {

void add_rvr_command(CLI::App& app);           // rvr threshold|forward|inverse|table
void add_sky_command(CLI::App& app);           // sky: sun, moon and background at a place, time
void add_scene_command(CLI::App& app);         // scene info|import
void add_schedule_command(CLI::App& app);      // schedule: one frame of the lightpoint scheduler
void add_display_command(CLI::App& app);       // display-threshold
void add_render_command(CLI::App& app);        // render: one frame of the raster HDR path
void add_calligraphic_command(CLI::App& app);  // calligraphic: one field per channel
void add_ilda_command(CLI::App& app);          // ilda info
void add_projectord_command(CLI::App& app);    // projectord: the emulated projector or DAC
void add_send_command(CLI::App& app);          // send: one projector from a fixed eye
void add_run_command(CLI::App& app);           // run: the frame loop
void add_ig_commands(CLI::App& app);           // ig (a CIGI 3.3 IG) and cigi-host
void add_emulate_command(CLI::App& app);       // emulate: one frame of the hybrid display
void add_check_command(CLI::App& app);         // check: the verifier
void add_qtg_command(CLI::App& app);           // qtg vgs|features|merge: Part 60 tests
void add_demo_command(CLI::App& app);          // demo: the main job
void add_view_command(CLI::App& app);          // view: the live window

}  // namespace caligo::cli
