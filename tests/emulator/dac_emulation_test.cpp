// projectord's DAC composite (emulator/dac_emulation.hpp): black and marked so before a whole
// field has been played; after one, the beam's spots in the file as in the summary.
#include "caligo/emulator/dac_emulation.hpp"

#include <unistd.h>

#include <filesystem>
#include <numeric>

#include <gtest/gtest.h>

#include "caligo/host/display_setup.hpp"
#include "caligo/raster/display.hpp"
#include "caligo/raster/image_io.hpp"

namespace caligo::emulator {
namespace {

TEST(DacComposite, BlackUntilAWholeFieldThenTheFieldsSpotsInFileAndSummary) {
  const host::DisplaySetup display = host::load_display_setup("default");
  const Channel channel = raster::display_channels(display.profile, 1).front();
  const calligraphic::DacModel dac = display.dac_or_default();
  DacComposite composite(dac, display.require_projector(), channel);
  const auto path = std::filesystem::temp_directory_path() /
                    ("caligo_dac_composite_" + std::to_string(::getpid()) + ".exr");

  const Result none = composite.write(path.string());
  EXPECT_FALSE(none["composite_field"].get<bool>());
  EXPECT_EQ(none["composite_spots"], 0);
  const raster::ExrImage black = raster::read_exr(path.string());
  EXPECT_EQ(black.width, display.profile.width_px);
  const std::vector<float>& y0 = black.channel("beam.Y");
  EXPECT_EQ(std::accumulate(y0.begin(), y0.end(), 0.0), 0.0);

  // Two fields of one lit point at the centre, the rest blanked at park.
  const auto per_field = static_cast<std::size_t>(dac.point_rate_pps / dac.field_rate_hz + 0.5);
  for (std::size_t k = 0; k < 2 * per_field; ++k) {
    protocol::ether_dream::Point p;
    if (k % per_field == 0) p.r = p.g = p.b = p.i = 0xffff;
    DacComposite::played_ether_dream(&composite, p);
  }
  const Result one = composite.write(path.string());
  EXPECT_TRUE(one["composite_field"].get<bool>());
  EXPECT_GE(one["composite_spots"].get<int>(), 1);
  EXPECT_GT(one["composite_landed_lx"].get<double>(), 0.0);
  const raster::ExrImage lit = raster::read_exr(path.string());
  const std::vector<float>& y1 = lit.channel("beam.Y");
  EXPECT_GT(std::accumulate(y1.begin(), y1.end(), 0.0), 0.0);
  std::filesystem::remove(path);
}

TEST(DacResults, AFreshDacCountsNothingAndAHeliosHasNoUnderrunsOrNaks) {
  const Result e = ether_dream_dac_result(firmware::EtherDreamDac());
  EXPECT_EQ(e["points_played"], 0);
  EXPECT_EQ(e["invalid_bytes"], 0);
  const Result h = helios_dac_result(firmware::HeliosDac("bench"));
  EXPECT_EQ(h["name"], "bench");
  EXPECT_EQ(h["underruns"], 0);
  EXPECT_EQ(h["naks"], 0);
  EXPECT_EQ(h["frames_received"], 0);
}

}  // namespace
}  // namespace caligo::emulator
