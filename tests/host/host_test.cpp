// The hybrid host: the frame every command shares, checked against the commands' own output, the
// renderer's full frame, and across the move of a light between the two paths.
#include "caligo/host/hybrid_host.hpp"

#include <gtest/gtest.h>

#include <unistd.h>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <unordered_map>
#include <variant>

#include "caligo/calligraphic/ilda.hpp"
#include "caligo/core/conditions.hpp"
#include "caligo/emulator/emulator.hpp"
#include "caligo/host/frame_images.hpp"
#include "caligo/raster/image_io.hpp"

namespace caligo::host {
namespace {

struct Airport {
  Scene scene = default_scene();
  IcaoThreshold threshold;
  Conditions conditions;
  EyePoint eye;
  explicit Airport(double rvr_ft = 1200.0, double eye_m = 1000.0) {
    ConditionInputs in;
    in.rvr = feet(rvr_ft);
    conditions = resolve_conditions(scene, threshold, in);
    eye = eye_on_approach(scene.runway_ends[conditions.runway_end], Metres(eye_m));
  }
};

std::filesystem::path temp_dir() {
  const auto d =
      std::filesystem::temp_directory_path() / ("caligo_host_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  return d;
}

int run(const std::string& command) {
  return std::system(command.c_str());  // NOLINT(cert-env33-c): the test's own binary
}

// The backgrounds under the beam read without a frame are the frame's own, bit for bit.
TEST(HybridHost, BackgroundsWithoutVideoAreTheFramesBits) {
  const Airport s(1200.0, 500.0);
  const raster::DisplayProfile display = raster::default_display();
  const HybridHost host(s.scene, raster::display_channels(display, 3), display,
                        calligraphic::default_projector(), s.threshold);
  const HostFrame with = host.frame(s.conditions, s.eye, 7, nullptr, true);
  const HostFrame without = host.frame(s.conditions, s.eye, 7, nullptr, false);
  int lights = 0;
  for (std::size_t k = 0; k < with.channels.size(); ++k) {
    const HostChannel& a = with.channels[k];
    const HostChannel& b = without.channels[k];
    ASSERT_TRUE(a.raster.has_value());
    EXPECT_FALSE(b.raster.has_value());
    EXPECT_EQ(a.background_cd_m2, b.background_cd_m2);
    EXPECT_EQ(a.background_cd_m2, a.raster->overlay_background_cd_m2);
    EXPECT_EQ(a.display_list, b.display_list);
    lights += static_cast<int>(a.calligraphic_lights.size());
  }
  EXPECT_GT(lights, 20);
}

// calligraphic's result and its ILDA file are the frame's fields: the totals the channels' sums,
// the busiest field's time, each point's code and its energy under the projector's encoding.
TEST(FrameFieldsResult, TotalsAndPointsAreTheFieldsOwn) {
  const Airport s(1200.0, 500.0);
  const raster::DisplayProfile display = raster::default_display();
  const std::vector<Channel> channels = raster::display_channels(display, 3);
  const calligraphic::CalligraphicProjector projector = calligraphic::default_projector();
  const HybridHost host(s.scene, channels, display, projector, s.threshold);
  const HostFrame f = host.frame(s.conditions, s.eye, 0, nullptr, false);
  const Result r = frame_fields_result(f, channels, projector);
  std::size_t points = 0;
  double busiest = 0.0;
  for (const HostChannel& c : f.channels) {
    points += c.field.points.size();
    busiest = std::max(busiest, c.field.used_s);
  }
  ASSERT_GT(points, 20u);
  EXPECT_EQ(r["points"], points);
  EXPECT_DOUBLE_EQ(r["used_s"].get<double>(), busiest);
  EXPECT_EQ(r["scheduled_calligraphic"], f.schedule.counts.calligraphic);
  ASSERT_EQ(r["channels"].size(), 3u);
  const calligraphic::Field& middle = f.channels[1].field;
  const Result& field = r["channels"][1]["field"];
  ASSERT_EQ(field.size(), middle.points.size());
  for (std::size_t i = 0; i < middle.points.size(); ++i) {
    EXPECT_EQ(field[i]["light_id"], middle.points[i].light_id);
    EXPECT_EQ(field[i]["code"], middle.points[i].code);
    EXPECT_DOUBLE_EQ(field[i]["code_energy_lx"].get<double>(),
                     projector.encoding().energy(middle.points[i].code));
  }
  const std::vector<calligraphic::IldaFrame> ilda = frame_ilda(f);
  ASSERT_EQ(ilda.size(), 3u);
  EXPECT_EQ(ilda[2].name, "ch 3");
  EXPECT_EQ(ilda[2].total, 3);
  EXPECT_EQ(ilda[1], calligraphic::field_to_ilda(middle, "ch 2", 1, 3));
}

// render's video and calligraphic's fields are the host frame's, byte for byte and point for
// point (before the host, render drew no field and never took back what a field shed).
TEST(HybridHost, CommandsGiveTheHostFrame) {
  const auto dir = temp_dir();
  const std::string png = (dir / "render.png").string(), ild = (dir / "field.ild").string();
  // A projector that takes 8 points a field: the rest of its lights are shed back to the video.
  const std::string display_file = (dir / "tight.toml").string();
  std::string projector_toml(calligraphic::default_projector_toml());
  projector_toml = projector_toml.substr(projector_toml.find("\n[calligraphic]"));
  const auto key = projector_toml.find("max_points = 4000");
  ASSERT_NE(key, std::string::npos);
  projector_toml.replace(key, 17, "max_points = 8");
  {
    std::ofstream f(display_file);
    f << raster::default_display_toml() << "\n" << projector_toml;
  }
  calligraphic::CalligraphicProjector tight = calligraphic::default_projector();
  tight.max_points = 8;
  const std::string common =
      " --rvr 1200ft --eye-distance 300m --threshold icao --channels 3 "
      "--display " +
      display_file;
  ASSERT_EQ(run(std::string(CALIGO_EXE) + " render" + common + " --frame 5 --out " + png +
                " > /dev/null"),
            0);
  ASSERT_EQ(
      run(std::string(CALIGO_EXE) + " calligraphic" + common + " --ilda " + ild + " > /dev/null"),
      0);
  const std::string exr = (dir / "emulate.exr").string();
  ASSERT_EQ(run(std::string(CALIGO_EXE) + " emulate" + common + " --frame 5 --exr " + exr +
                " > /dev/null"),
            0);
  const Airport s(1200.0, 300.0);
  const raster::DisplayProfile display = raster::default_display();
  const HybridHost host(s.scene, raster::display_channels(display, 3), display, tight, s.threshold);
  const HostFrame f = host.frame(s.conditions, s.eye, 5);
  EXPECT_GT(f.shed(), 50);  // the video holds them

  const raster::Rgb8Image image = raster::read_png_rgb8(png);
  ASSERT_EQ(image.width, display.width_px * 3);
  ASSERT_EQ(image.height, display.height_px);
  std::size_t differ = 0;
  for (int k = 0; k < 3; ++k) {
    const std::vector<std::uint8_t>& v = f.channels[static_cast<std::size_t>(k)].raster->video;
    for (int y = 0; y < display.height_px; ++y) {
      for (int x = 0; x < display.width_px; ++x) {
        for (int c = 0; c < 3; ++c) {
          const std::size_t at =
              3 * (static_cast<std::size_t>(y) * image.width + k * display.width_px + x) + c;
          differ +=
              image.pixels[at] != v[3 * (static_cast<std::size_t>(y) * display.width_px + x) + c];
        }
      }
    }
  }
  EXPECT_EQ(differ, 0u);

  const calligraphic::IldaFile file = calligraphic::read_ilda(ild);
  ASSERT_EQ(file.frames.size(), 3u);
  int points = 0;
  for (std::size_t k = 0; k < 3; ++k) {
    const calligraphic::IldaFrame want = calligraphic::field_to_ilda(
        f.channels[k].field, "ch " + std::to_string(k + 1), static_cast<std::uint16_t>(k), 3);
    EXPECT_EQ(file.frames[k].points, want.points) << "channel " << k;
    points += static_cast<int>(f.channels[k].field.points.size());
  }
  EXPECT_EQ(points, 8);

  // emulate: its composite is its host's frame, composited (the emulator's host draws lights
  // down to a quarter of threshold, so that the display decides what is seen: its own frame,
  // not render's). The command's EXR against the emulator run here, float for float; and the
  // emulated frame holds that host frame's video bytes and field points.
  // The projector as the command read it from the display file (its numbers parsed from text).
  std::ifstream text(display_file);
  const std::string toml((std::istreambuf_iterator<char>(text)), std::istreambuf_iterator<char>());
  const std::optional<calligraphic::CalligraphicProjector> parsed =
      calligraphic::parse_projector(toml, display_file);
  ASSERT_TRUE(parsed);
  const emulator::HybridEmulator emu(s.scene, raster::display_channels(display, 3), display,
                                     *parsed, s.threshold);
  const emulator::EmulatedFrame e = emu.emulate(s.conditions, s.eye, emulator::DrawMode::mixed, 5);
  const HostFrame hf = emu.host(emulator::DrawMode::mixed).frame(s.conditions, s.eye, 5);
  const raster::ExrImage written = raster::read_exr(exr);
  ASSERT_EQ(written.width, display.width_px * 3);
  // The file says what it shows (docs/image-formats.md): its attributes read back against the
  // conditions resolved here from the same options.
  const auto attribute = [&](const std::string& name) -> const raster::ExrAttribute* {
    for (const raster::ExrNamedAttribute& a : written.attributes) {
      if (a.name == name) return &a.value;
    }
    ADD_FAILURE() << "the EXR lacks " << name;
    return nullptr;
  };
  const auto number = [&](const std::string& name) {
    const raster::ExrAttribute* a = attribute(name);
    return a != nullptr && std::holds_alternative<double>(*a) ? std::get<double>(*a) : NAN;
  };
  const auto text_of = [&](const std::string& name) {
    const raster::ExrAttribute* a = attribute(name);
    return a != nullptr && std::holds_alternative<std::string>(*a) ? std::get<std::string>(*a)
                                                                   : std::string("?");
  };
  EXPECT_DOUBLE_EQ(number("caligo.rvr_m"), 1200 * 0.3048);
  EXPECT_DOUBLE_EQ(number("caligo.sigma_per_m"), s.conditions.extinction.sigma.value());
  EXPECT_DOUBLE_EQ(number("caligo.mor_m"), s.conditions.extinction.mor.value());
  EXPECT_DOUBLE_EQ(number("caligo.background_cd_m2"), s.conditions.background.value());
  EXPECT_EQ(text_of("caligo.governing"), std::string(to_string(s.conditions.extinction.governing)));
  EXPECT_EQ(text_of("caligo.threshold_model"), std::string(s.threshold.name()));
  EXPECT_EQ(text_of("caligo.mode"), "mixed");
  EXPECT_EQ(number("caligo.channels"), 3.0);
  EXPECT_DOUBLE_EQ(number("caligo.display_peak_cd_m2"), display.eotf.peak().value());
  EXPECT_DOUBLE_EQ(number("caligo.display_black_cd_m2"), display.eotf.black().value());
  const std::vector<float>& composite = written.channel("composite.Y");
  std::size_t composite_differ = 0, video_differ = 0;
  for (int k = 0; k < 3; ++k) {
    const emulator::ChannelEmulation& c = e.channels[static_cast<std::size_t>(k)];
    const HostChannel& hc = hf.channels[static_cast<std::size_t>(k)];
    const std::vector<std::uint8_t>& v = hc.raster->video;
    ASSERT_EQ(c.video.size(), v.size());
    for (std::size_t i = 0; i < v.size(); ++i) video_differ += c.video[i] != v[i];
    ASSERT_EQ(c.field.points.size(), hc.field.points.size());
    for (std::size_t i = 0; i < hc.field.points.size(); ++i) {
      EXPECT_EQ(c.field.points[i].light_id, hc.field.points[i].light_id);
      EXPECT_EQ(c.field.points[i].dac_x, hc.field.points[i].dac_x);
      EXPECT_EQ(c.field.points[i].dac_y, hc.field.points[i].dac_y);
    }
    for (int y = 0; y < display.height_px; ++y) {
      for (int x = 0; x < display.width_px; ++x) {
        const std::size_t at =
            static_cast<std::size_t>(y) * written.width + k * display.width_px + x;
        composite_differ += composite[at] != c.composite.at(x, y);
      }
    }
  }
  EXPECT_EQ(video_differ, 0u);
  EXPECT_EQ(composite_differ, 0u);
  std::filesystem::remove_all(dir);
}

// A light the field sheds is drawn raster in the same frame with the illuminance the beam would
// have delivered (within 2 %, the code's and the splat's quantisation), up to the raster
// ceiling; beyond it the raster holds its ceiling and only the beam keeps rising.
TEST(HybridHost, ShedLightKeepsItsIlluminance) {
  const Airport s(1800.0, 600.0);
  const raster::DisplayProfile display = raster::default_display();
  const std::vector<Channel> channels = raster::display_channels(display, 1);
  calligraphic::CalligraphicProjector roomy = calligraphic::default_projector();
  calligraphic::CalligraphicProjector tight = roomy;
  tight.max_points = 1;  // every light but one goes back to raster
  const HybridHost beam(s.scene, channels, display, roomy, s.threshold);
  const HybridHost shed(s.scene, channels, display, tight, s.threshold);
  const HostFrame a = beam.frame(s.conditions, s.eye, 0);
  const HostFrame b = shed.frame(s.conditions, s.eye, 0);
  ASSERT_GT(a.channels[0].field.points.size(), 20u);
  EXPECT_LE(b.channels[0].field.points.size(), 1u);
  EXPECT_GE(b.shed(), static_cast<int>(a.channels[0].field.points.size()) - 1);
  std::unordered_map<std::uint32_t, const raster::RasterSplat*> splat;
  for (const raster::RasterSplat& r : b.channels[0].raster->splats) splat[r.id] = &r;
  int compared = 0, above = 0;
  for (const calligraphic::FieldPoint& p : a.channels[0].field.points) {
    const auto it = splat.find(p.light_id);
    if (it == splat.end()) continue;  // the one the tight field kept
    const raster::RasterSplat& r = *it->second;
    if (r.clipped) {
      ++above;
      EXPECT_LT(r.target_lx, p.delivered_lx) << "light " << p.light_id;
      continue;
    }
    ++compared;
    EXPECT_NEAR(r.target_lx / p.delivered_lx, 1.0, 0.02) << "light " << p.light_id;
  }
  EXPECT_GT(compared, 20);
  EXPECT_GT(above, 0) << "no light above the raster ceiling: the case is not covered";
}

// The beam order is kept from field to field: seeded by the previous field, a field of the same
// lights keeps its order.
TEST(HybridHost, BeamOrderKeptFromThePreviousField) {
  const Airport s(1200.0, 800.0);
  const raster::DisplayProfile display = raster::default_display();
  const HybridHost host(s.scene, raster::display_channels(display, 1), display,
                        calligraphic::default_projector(), s.threshold);
  const HostFrame first = host.frame(s.conditions, s.eye, 0, nullptr, false);
  EyePoint moved = s.eye;
  moved.east_m += 0.5;
  const HostFrame second = host.frame(s.conditions, moved, 1, &first, false);
  const auto ids = [](const HostFrame& f) {
    std::vector<std::uint32_t> v;
    for (const calligraphic::FieldPoint& p : f.channels[0].field.points) v.push_back(p.light_id);
    return v;
  };
  ASSERT_GT(ids(first).size(), 20u);
  EXPECT_EQ(ids(first), ids(second));
  EXPECT_EQ(second.channels[0].field.improving_moves, 0);
}

TEST(HybridHost, RasterOnlyWithoutAProjector) {
  const Airport s;
  const raster::DisplayProfile display = raster::default_display();
  const HybridHost host(s.scene, raster::display_channels(display, 1), display, std::nullopt,
                        s.threshold);
  const HostFrame f = host.frame(s.conditions, s.eye, 0, nullptr, false);
  EXPECT_TRUE(f.channels[0].display_list.empty());
  EXPECT_EQ(f.calligraphic_lights(), 0);
  EXPECT_GT(f.raster_lights(), 20);
}

}  // namespace
}  // namespace caligo::host
