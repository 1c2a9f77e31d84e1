// caligo: one executable, one subcommand per job. Exit codes: 0 success, 1 a check failed,
// 2 bad usage or bad input (the message names the option or file at fault).
#include "commands.hpp"
#include "options.hpp"

#include <malloc.h>

#include <cstdio>
#include <exception>
#include <iostream>

#include <CLI/CLI.hpp>

int main(int argc, char** argv) {
  using namespace caligo::cli;
  // Frames (8 MB a 1920 x 1080 channel) from the heap, and kept there when freed: glibc would
  // map each afresh and give it back, and every fresh page faults — on a virtual machine 30 ms
  // a frame, more than rendering it (bench/emulator_bench.cpp, BM_EmulateFrame: 260 -> 57 ms).
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  CLI::App app{
      "caligo: physically exact RVR for hybrid raster/calligraphic flight-simulator displays"};
  app.name("caligo");
  app.require_subcommand(1);
  app.set_version_flag("--version", "caligo 0.1.0");
  add_rvr_command(app);
  add_sky_command(app);
  add_scene_command(app);
  add_schedule_command(app);
  add_display_command(app);
  add_render_command(app);
  add_calligraphic_command(app);
  add_ilda_command(app);
  add_projectord_command(app);
  add_send_command(app);
  add_run_command(app);
  add_ig_commands(app);
  add_emulate_command(app);
  add_check_command(app);
  add_qtg_command(app);
  add_demo_command(app);
  add_view_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);  // prints CLI11's message naming the option
    return kExitBadInput;
  } catch (const CheckFailed&) {
    return kExitCheckFailed;
  } catch (const UsageError& e) {
    std::cerr << "caligo: error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "caligo: error: " << e.what() << "\n";
    return kExitBadInput;
  }
  return kExitOk;
}
