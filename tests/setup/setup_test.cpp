// caligo::setup: a pipeline from a user's settings, the one reading the command line, Python and
// test matrices share. Values against independent ones (the unit factors' definitions, the
// scene's own runway), and each error naming the option at fault, word for word.
#include "caligo/setup/display_settings.hpp"
#include "caligo/setup/frame_attributes.hpp"
#include "caligo/setup/pipeline_setup.hpp"
#include "caligo/setup/run_settings.hpp"

#include <unistd.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <sstream>

namespace caligo::setup {
namespace {

// The option a setting's error names, and its message.
std::pair<std::string, std::string> error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const SettingError& e) {
    return {e.option(), e.what()};
  }
  return {"", "no error"};
}

TEST(ConditionSettings, ResolveTheDefaultsAsTheCommandLineDoes) {
  const ConditionSettings s;  // --rvr 1200ft, night, the default airport, eye on the runway
  const PipelineSetup p = s.resolve();
  EXPECT_DOUBLE_EQ(p.conditions.rvr.value(), 1200 * 0.3048);  // 1 ft = 0.3048 m exactly
  EXPECT_EQ(p.scene.name, default_scene().name);
  EXPECT_EQ(p.channels.size(), 3u);
  EXPECT_EQ(std::string(p.threshold->name()), "icao");
  // The eye: on the landing end's runway, at the aiming point, 5 m up (eye_on_approach at 0).
  const EyePoint want = eye_on_approach(p.scene.runway_ends[p.conditions.runway_end], Metres(0));
  EXPECT_EQ(p.eye.east_m, want.east_m);
  EXPECT_EQ(p.eye.up_m, want.up_m);
  const Result r = conditions_result(p);
  EXPECT_DOUBLE_EQ(r["rvr_m"].get<double>(), 365.76);
  EXPECT_EQ(r["threshold_model"], "icao");
  EXPECT_EQ(r.begin().key(), "scene");  // key order as documented
}

TEST(ConditionSettings, AnEyeGivenByPositionAndHeading) {
  ConditionSettings s;
  s.eye = "10,-20,30.5";
  s.heading = "280deg";
  s.pitch = "-3";
  const PipelineSetup p = s.resolve();
  EXPECT_EQ(p.eye.east_m, 10.0);
  EXPECT_EQ(p.eye.north_m, -20.0);
  EXPECT_EQ(p.eye.up_m, 30.5);
  EXPECT_EQ(p.eye.heading_deg, 280.0);
  EXPECT_EQ(p.eye.pitch_deg, -3.0);
}

TEST(ConditionSettings, EachBadSettingNamesItsOption) {
  const auto with = [](const std::function<void(ConditionSettings&)>& change) {
    return error_of([&] {
      ConditionSettings s;
      change(s);
      (void)s.resolve();
    });
  };
  EXPECT_EQ(with([](auto& s) { s.rvr = "0m"; }),
            std::make_pair(std::string("--rvr"),
                           std::string("--rvr: '0m': a length must be greater than zero")));
  EXPECT_EQ(with([](auto& s) { s.background = "8"; }).first, "--background");
  EXPECT_EQ(with([](auto& s) { s.eye = "1,2"; }),
            std::make_pair(std::string("--heading"),
                           std::string("--heading: required with --eye (degrees east of north)")));
  EXPECT_EQ(with([](auto& s) {
              s.eye = "1,2";
              s.heading = "0";
            }),
            std::make_pair(std::string("--eye"),
                           std::string("--eye: '1,2' is not x,y,z (three numbers)")));
  EXPECT_EQ(with([](auto& s) {
              s.eye = "1,2,3";
              s.eye_distance = "1km";
            }).first,
            "--eye");
  EXPECT_EQ(with([](auto& s) { s.sky.lat = "47"; }),
            std::make_pair(std::string("--lat"),
                           std::string("--lat/--lon: give --time too (the sky needs a time)")));
  EXPECT_EQ(with([](auto& s) { s.sky.time = "yesterday"; }).first, "--time");
  EXPECT_EQ(with([](auto& s) { s.light.circuit_steps = "edge=9"; }).first, "--step");
  EXPECT_EQ(with([](auto& s) { s.fog.top = "-1m"; }).first, "--fog-top");
  EXPECT_EQ(with([](auto& s) { s.runway = "99X"; }).first, "--runway");
  EXPECT_EQ(with([](auto& s) { s.threshold.model = "custom"; }),
            std::make_pair(std::string("--calibration"),
                           std::string("--calibration: the custom threshold model needs a "
                                       "calibration file")));
  EXPECT_EQ(with([](auto& s) { s.scene = "/nonexistent.toml"; }).first, "--scene");
  EXPECT_EQ(with([](auto& s) { s.scene_within = "10km"; }),
            std::make_pair(std::string("--within"),
                           std::string("--within and --of go with --scene PATH:* (an apt.dat's "
                                       "airports)")));
}

TEST(SceneSetting, AnAptDatAirportAndItsRadiusForms) {
  const std::string apt = std::string(CALIGO_TEST_DATA_DIR) + "/apt/fixture_1000.dat";
  const Scene s = load_scene_setting(apt + ":XKLA:16");
  ASSERT_FALSE(s.runway_ends.empty());
  EXPECT_EQ(s.runway_ends.front().designator, "16");
  EXPECT_EQ(error_of([&] { (void)load_scene_setting(apt + ":*"); }),
            std::make_pair(std::string("--scene"),
                           "--scene " + apt + ":*: give --within DISTANCE and --of LAT,LON"));
  EXPECT_EQ(error_of([&] { (void)load_scene_setting(apt + ":*", "10km", "91,0"); }).first, "--of");
  EXPECT_EQ(error_of([&] { (void)load_scene_setting(apt + ":*", "ten", "0,0"); }).first,
            "--within");
}

TEST(Settings, ReadTheirUnitsOnce) {
  LightSettings l;
  l.light = "10kcd";
  l.step = 5;
  EXPECT_DOUBLE_EQ(l.intensity().value(), 10000.0);
  SkySettings sky;
  sky.lat = "47.45";
  sky.lon = "8.56";
  sky.elevation = "1000ft";
  EXPECT_DOUBLE_EQ(sky.observer().elevation.value(), 304.8);
  sky.lat = "91";
  EXPECT_EQ(
      error_of([&] { (void)sky.observer(); }),
      std::make_pair(std::string("--lat"), std::string("--lat: 91 is outside -90..90 degrees")));
  FogSettings fog;
  EXPECT_FALSE(fog.shape());
  fog.top = "100ft";
  ASSERT_TRUE(fog.shape());
  EXPECT_DOUBLE_EQ(fog.shape()->top.value(), 30.48);
  ThresholdSettings t;
  t.night_switch = "dusk";
  EXPECT_EQ(error_of([&] { (void)t.build(); }).first, "--night-switch");
}

// A run's settings: the approach at its distance, speed and slope; a missing runway, a bad file,
// a rate above 1000 Hz and an open-ended fixed eye each named by their option.
TEST(RunSettings, TheApproachFramesAndRateFromTheirSettings) {
  const Scene scene = default_scene();
  TrajectorySettings s;
  s.speed = "70m/s";
  const host::Trajectory t = s.resolve(&scene.runway_ends[0], "3km");
  // 3 km to the threshold at 70 m/s, then the roll-out: at least 3000 / 70 s.
  EXPECT_GE(t.duration_s(), 3000.0 / 70.0);
  s.approach_from = "6km";
  EXPECT_GE(s.resolve(&scene.runway_ends[0], "3km").duration_s(), 6000.0 / 70.0);
  EXPECT_EQ(error_of([&] { (void)s.resolve(nullptr, "3km"); }),
            std::make_pair(std::string("--approach-from"),
                           std::string("--approach-from: the scene has no runway; give --eye or "
                                       "--trajectory")));
  s.approach_from = "far";
  EXPECT_EQ(error_of([&] { (void)s.resolve(&scene.runway_ends[0], "3km"); }).first,
            "--approach-from");
  s.trajectory = "/nonexistent.csv";
  EXPECT_EQ(error_of([&] { (void)s.resolve(&scene.runway_ends[0], "3km"); }).first, "--trajectory");

  EXPECT_DOUBLE_EQ(read_rate_setting("--rate", "1kHz"), 1000.0);
  EXPECT_EQ(error_of([] { (void)read_rate_setting("--rate", "2kHz"); }),
            std::make_pair(std::string("--rate"), std::string("--rate: at most 1000 Hz")));

  // --duration rounds up at the rate; a timeline or trajectory runs to its end inclusive.
  EXPECT_EQ(resolve_frame_count(0, "1.01s", 60.0, std::nullopt, 0.0), 61);
  EXPECT_EQ(resolve_frame_count(0, "", 60.0, 2.0, 50.0), 121);
  EXPECT_EQ(resolve_frame_count(0, "", 60.0, std::nullopt, 0.5), 31);
  EXPECT_EQ(resolve_frame_count(7, "", 60.0, std::nullopt, 0.0), 7);
  EXPECT_EQ(error_of([] { (void)resolve_frame_count(7, "1s", 60.0, std::nullopt, 0.0); }).first,
            "--frames");
  EXPECT_EQ(error_of([] { (void)resolve_frame_count(0, "", 60.0, std::nullopt, 0.0); }).first,
            "--frames");
}

// B given or from the sky, never both; the sky's CSV line carries the values its result does.
TEST(BackgroundSettings, GivenOrFromTheSkyAndTheSkyAsCsv) {
  BackgroundSettings b;
  EXPECT_EQ(error_of([&] { (void)b.resolve(); }),
            std::make_pair(std::string("--background"),
                           std::string("--background is required (cd/m2, nt, fL), or "
                                       "--lat/--lon/--time")));
  b.background = "2fL";
  EXPECT_NEAR(b.resolve().background.value(), 2.0 * 3.4262591, 1e-6);  // 1 fL = 1/π cd/ft²
  EXPECT_FALSE(b.resolve().sky);
  b.sky.lat = "47.45";
  b.sky.lon = "8.56";
  b.sky.time = "2026-12-13T12:00Z";
  EXPECT_EQ(error_of([&] { (void)b.resolve(); }).first, "--background");
  b.background.clear();
  const BackgroundSettings::Resolved r = b.resolve();
  ASSERT_TRUE(r.sky);
  EXPECT_EQ(r.background.value(), r.sky->background.value());
  const Result sky = sky_result(*r.sky);
  std::istringstream csv(sky_csv_row(*r.sky));
  std::string time, field;
  std::getline(csv, time, ',');
  std::getline(csv, field, ',');  // sun azimuth
  std::getline(csv, field, ',');  // sun elevation, to 6 decimals
  EXPECT_NEAR(std::stod(field), sky["sun"]["elevation_deg"].get<double>(), 1e-6);
  const std::string header = sky_csv_header();
  EXPECT_EQ(std::count(header.begin(), header.end(), ','), 10);
}

// An image generator's frame as the surfaces: split into the channels, its layer checked by name,
// its own attributes reported back.
TEST(BackgroundExr, TheLayerSplitIntoChannelsAndItsAttributesReported) {
  ConditionSettings settings;
  settings.channels = 2;
  PipelineSetup setup = settings.resolve();
  raster::DisplayProfile display = raster::default_display();
  display.width_px = 4;
  display.height_px = 2;
  std::vector<float> y(8 * 2);
  for (std::size_t i = 0; i < y.size(); ++i) y[i] = static_cast<float>(i);
  const auto path = std::filesystem::temp_directory_path() /
                    ("caligo_background_" + std::to_string(::getpid()) + ".exr");
  const raster::ExrLayer layers[] = {{"scene.Y", y}};
  const std::vector<raster::ExrNamedAttribute> attrs = {{"caligo.rvr_m", 550.0}};
  raster::write_exr(path.string(), 8, 2, layers, attrs);
  const Result r = load_background_exr(path.string(), "scene.Y", display, setup);
  EXPECT_EQ(r["width"], 8);
  EXPECT_DOUBLE_EQ(r["attributes"]["caligo.rvr_m"].get<double>(), 550.0);
  ASSERT_TRUE(setup.conditions.surface_images);
  ASSERT_EQ(setup.conditions.surface_images->size(), 2u);
  // The second channel starts 4 pixels (one display width) into the row.
  EXPECT_EQ((*setup.conditions.surface_images)[1].cd_m2[0], 4.0f);
  EXPECT_EQ((*setup.conditions.surface_images)[1].cd_m2[4], 12.0f);
  const auto [option, message] =
      error_of([&] { (void)load_background_exr(path.string(), "scene.Z", display, setup); });
  EXPECT_EQ(option, "--background-layer");
  EXPECT_NE(message.find("has no layer 'scene.Z' (it has scene.Y)"), std::string::npos);
  EXPECT_EQ(error_of([&] {
              (void)load_background_exr("/nonexistent.exr", "scene.Y", display, setup);
            }).first,
            "--background-exr");
  std::filesystem::remove(path);
}

// The display read once; the pipeline's host on its channels, or one of them; the projector
// links; each error named by --display or --projector.
TEST(DisplaySettings, TheHostOnTheDisplaysChannelsAndErrorsNamed) {
  const host::DisplaySetup display = load_display_setting("default");
  PipelineSetup setup = ConditionSettings().resolve();
  const auto all = make_pipeline_host(setup, display.profile, display.projector, 3);
  EXPECT_EQ(setup.channels.size(), 3u);
  EXPECT_EQ(all->channels().size(), 3u);
  const std::vector<Channel> three = setup.channels;
  const auto one = make_pipeline_host(setup, display.profile, display.projector, 3, {}, 2);
  ASSERT_EQ(setup.channels.size(), 1u);
  EXPECT_EQ(setup.channels[0].name, three[2].name);
  EXPECT_EQ(error_of([] { (void)load_display_setting("/nonexistent.toml"); }).first, "--display");
  EXPECT_EQ(error_of([&] { (void)open_projector_setting({"tcp://nowhere"}, 3, display); }),
            std::make_pair(std::string("--projector"),
                           std::string("--projector: give HOST:PORT, e.g. 127.0.0.1:7700")));
  EXPECT_EQ(open_projector_setting({}, 3, display).size(), 3u);
}

}  // namespace
}  // namespace caligo::setup
