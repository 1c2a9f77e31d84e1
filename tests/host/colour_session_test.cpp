// A mixed-version session (issue 19): the same hybrid frame's calligraphic field sent over a
// ProjectorLink to firmware from before colour (protocol version 1) and to firmware with colour
// (version 2), each on its own in-process link and thread. Each projector's beam, as its
// sequencer ran it, is composited by the beam emulator and measured by the verifier's photometer
// fit: the version 1 projector draws every light white, the version 2 projector draws each light
// in the colour the host meant, and both deliver the same luminance.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <thread>

#include <gtest/gtest.h>

#include "../support/served_firmware.hpp"

#include "caligo/core/conditions.hpp"
#include "caligo/core/scene.hpp"
#include "caligo/core/threshold.hpp"
#include "caligo/emulator/display_emulation.hpp"
#include "caligo/emulator/verifier.hpp"
#include "caligo/firmware/projector_firmware.hpp"
#include "caligo/host/hybrid_host.hpp"
#include "caligo/host/projector_link.hpp"
#include "caligo/protocol/transport.hpp"

namespace caligo::host {
namespace {

using namespace std::chrono_literals;

using testing_support::ServedFirmware;

// A three-laser calligraphic projector: 635, 532 and 465 nm (their CIE 1931 spectral
// chromaticities), white D65.
calligraphic::CalligraphicProjector laser_projector() {
  calligraphic::CalligraphicProjector p = calligraphic::default_projector();
  p.name = "three-laser projector";
  p.primaries = Primaries{{0.7140, 0.2859}, {0.1700, 0.7965}, {0.1355, 0.0399}, kD65};
  return p;
}

TEST(ColourSession, AVersionOneProjectorDrawsWhiteAndAVersionTwoOneDrawsColour) {
  const Scene scene = default_scene();
  const IcaoThreshold icao;
  const raster::DisplayProfile display = raster::default_display();
  const calligraphic::CalligraphicProjector projector = laser_projector();
  const HybridHost host(scene, raster::display_channels(display, 3), display, projector, icao);
  ConditionInputs in;
  in.rvr = feet(1200.0);
  const Conditions c = resolve_conditions(scene, icao, in);
  const EyePoint eye = eye_on_approach(scene.runway_ends[0], Metres(250.0));
  const HostFrame frame = host.frame(c, eye, 0, nullptr, false);
  const HostChannel& centre = frame.channels[1];
  ASSERT_GT(centre.display_list.size(), 20u);
  int coloured = 0;  // lights the host means to draw clearly away from white
  for (const calligraphic::FieldPoint& p : centre.field.points) {
    coloured += delta_uv(p.colour.shown, kD65) > 0.05;
  }
  ASSERT_GE(coloured, 10);

  const emulator::BeamEmulator beam(projector, display.width_px, display.height_px,
                                    display.horizontal_fov_deg, display.vertical_fov_deg());
  // Each light where the host put it, in the colour it meant, with the spot of the current its
  // projector ran (a white dwell and a coloured one of the same luminance differ in current).
  const auto drawn_by = [&](std::span<const firmware::BeamCommand> commands) {
    std::vector<emulator::DrawnLight> drawn;
    std::size_t k = 0;
    for (const firmware::BeamCommand& cmd : commands) {
      if (!cmd.lit) continue;
      const calligraphic::FieldPoint& p = centre.field.points.at(k++);
      emulator::DrawnLight d;
      d.id = p.light_id, d.path = DisplayPath::calligraphic;
      const emulator::Landing at = beam.landing(p.dac_x, p.dac_y);
      const raster::PointSpreadProfile& spot = beam.spot(cmd.current_level);
      d.x_px = at.x_px, d.y_px = at.y_px, d.sigma_px = spot.sigma_px();
      d.radius_px = spot.radius_px();
      d.shown_colour = p.colour.shown, d.in_gamut = p.colour.in_gamut, d.colour_drawn = true;
      drawn.push_back(d);
    }
    return drawn;
  };
  std::vector<emulator::DrawnLight> drawn;
  std::vector<std::vector<emulator::LightMeasurement>> measured;
  for (const std::uint8_t version : {std::uint8_t{1}, std::uint8_t{2}}) {
    SCOPED_TRACE(testing::Message() << "firmware speaking up to version " << int(version));
    firmware::FirmwareConfig config;
    config.max_version = version;
    config.beam = emulator::beam_model_of(projector);
    auto [host_end, projector_end] = protocol::in_process_pair();
    ServedFirmware served(std::move(projector_end), config);
    ProjectorLink link(std::move(host_end));
    EXPECT_EQ(link.version(), version);
    const std::uint32_t id = link.commit(centre.display_list);
    ASSERT_TRUE(link.wait_drawn(id, 2000ms));
    const firmware::ProjectorFirmware& fw = served.stop();
    ASSERT_EQ(fw.executing_list_id(), id);
    raster::HdrFrame lit(display.width_px, display.height_px, display.horizontal_fov_deg,
                         display.vertical_fov_deg());
    const raster::HdrFrame dark = lit;
    const emulator::BeamFieldReport r =
        beam.accumulate(fw.beam(), fw.sequencer(), projector.field_budget_s, lit);
    ASSERT_EQ(r.points, centre.display_list.size());
    drawn = drawn_by(fw.beam());
    measured.push_back(emulator::measure_lights(lit, dark, drawn, icao));
  }
  const auto& white = measured[0];
  const auto& colour = measured[1];
  int compared = 0, coloured_measured = 0;
  double worst_white = 0.0, worst_colour = 0.0, worst_luminance = 0.0;
  for (std::size_t i = 0; i < drawn.size(); ++i) {
    if (!white[i].resolved || !colour[i].resolved || !white[i].colour_measured ||
        !colour[i].colour_measured) {
      continue;
    }
    ++compared;
    // Version 1: white, whatever the host meant.
    EXPECT_LT(delta_uv(white[i].measured_colour, kD65), 1e-4) << drawn[i].id;
    // Version 2: the colour the host meant (to the fit's precision).
    EXPECT_LT(delta_uv(colour[i].measured_colour, drawn[i].shown_colour), 0.005) << drawn[i].id;
    coloured_measured += delta_uv(colour[i].measured_colour, kD65) > 0.05;
    // The same luminance on both: the code is the luminance energy in either version.
    EXPECT_NEAR(colour[i].delivered_lx / white[i].delivered_lx, 1.0, 0.006) << drawn[i].id;
    worst_white = std::max(worst_white, delta_uv(white[i].measured_colour, kD65));
    worst_colour =
        std::max(worst_colour, delta_uv(colour[i].measured_colour, drawn[i].shown_colour));
    worst_luminance =
        std::max(worst_luminance, std::fabs(colour[i].delivered_lx / white[i].delivered_lx - 1));
  }
  std::printf(
      "%d lights measured on both (%d in colour): version 1 worst du'v' from white %.2e, "
      "version 2 worst du'v' from the colour meant %.2e, luminance worst %.2f %%\n",
      compared, coloured_measured, worst_white, worst_colour, 100.0 * worst_luminance);
  EXPECT_GE(compared, 20);
  EXPECT_GE(coloured_measured, 10);
}

}  // namespace
}  // namespace caligo::host
