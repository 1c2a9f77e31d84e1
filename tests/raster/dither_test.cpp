#include "caligo/raster/dither.hpp"

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace caligo::raster {
namespace {

TEST(BlueNoise, EveryThresholdOnceAndEvenOverEachPatch) {
  const auto& m = blue_noise_mask();
  std::set<int> ranks;
  for (float v : m) ranks.insert(static_cast<int>(v * 4096));
  EXPECT_EQ(ranks.size(), 4096u);
  for (double p : {0.05, 0.25, 0.5, 0.77, 0.95}) {
    for (int py = 0; py < 4; ++py) {
      for (int px = 0; px < 4; ++px) {
        int below = 0;
        for (int y = 0; y < 16; ++y) {
          for (int x = 0; x < 16; ++x) below += m[(py * 16 + y) * 64 + px * 16 + x] < p;
        }
        EXPECT_NEAR(below, 256 * p, 1.0) << p;  // each of the 256 levels once per window
      }
    }
  }
}

std::vector<std::uint8_t> dither_uniform(const Eotf& eotf, double luminance, std::uint64_t frame,
                                         int w = 64, int h = 64) {
  std::vector<float> frame_l(static_cast<std::size_t>(w * h), static_cast<float>(luminance));
  std::vector<std::uint8_t> out(frame_l.size());
  dither_to_8bit(frame_l, w, h, eotf, frame, out);
  return out;
}

TEST(Dither, PatchMeanEqualsTheFloatCode) {
  const Eotf eotf = default_display().eotf;
  for (double code : {40.3, 100.5, 180.77, 250.1}) {
    const auto out = dither_uniform(eotf, eotf.luminance(code / 255.0).value(), 7);
    for (int py = 0; py < 4; ++py) {
      for (int px = 0; px < 4; ++px) {
        double sum = 0.0;
        for (int y = 0; y < 16; ++y) {
          for (int x = 0; x < 16; ++x) sum += out[(py * 16 + y) * 64 + px * 16 + x];
        }
        EXPECT_NEAR(sum / 256.0, code, 0.02) << code;
      }
    }
  }
}

TEST(Dither, UnbiasedInLinearLightAtTheDarkestCodes) {
  // A display with a true black, where the darkest codes differ most in light.
  const Eotf eotf = Eotf::gamma(2.2, CandelaPerM2(0.0), CandelaPerM2(20.0));
  for (int lo = 0; lo < 3; ++lo) {
    const double l_lo = eotf.luminance(lo / 255.0).value();
    const double l_hi = eotf.luminance((lo + 1) / 255.0).value();
    const double target = l_lo + 0.4 * (l_hi - l_lo);
    double light = 0.0;
    for (std::uint64_t frame = 0; frame < 64; ++frame) {
      const auto out = dither_uniform(eotf, target, frame, 16, 16);
      for (std::uint8_t c : out) light += eotf.luminance(c / 255.0).value();
    }
    EXPECT_NEAR(light / (64.0 * 256.0) / target, 1.0, 0.01) << "code " << lo;
  }
}

TEST(Dither, NoBandingOnASlowRamp) {
  const Eotf eotf = default_display().eotf;
  const int w = 1024, h = 64;
  std::vector<float> ramp(static_cast<std::size_t>(w * h));
  std::vector<double> code(w);
  for (int x = 0; x < w; ++x) {
    code[x] = 20.0 + 4.0 * x / (w - 1);
    for (int y = 0; y < h; ++y)
      ramp[y * w + x] = static_cast<float>(eotf.luminance(code[x] / 255.0).value());
  }
  std::vector<std::uint8_t> out(ramp.size());
  dither_to_8bit(ramp, w, h, eotf, 3, out);
  // Every band of 16 columns follows the ramp: no step of a whole code anywhere.
  for (int band = 0; band < w / 16; ++band) {
    double sum = 0.0, want = 0.0;
    for (int x = band * 16; x < band * 16 + 16; ++x) {
      want += code[x] * h;
      for (int y = 0; y < h; ++y) sum += out[y * w + x];
    }
    EXPECT_NEAR(sum / (16.0 * h), want / (16.0 * h), 0.05) << "band " << band;
  }
}

TEST(Dither, DeterministicByFrameAndMovingBetweenFrames) {
  const Eotf eotf = default_display().eotf;
  const double l = eotf.luminance(100.5 / 255.0).value();
  EXPECT_EQ(dither_uniform(eotf, l, 5), dither_uniform(eotf, l, 5));
  EXPECT_NE(dither_uniform(eotf, l, 5), dither_uniform(eotf, l, 6));
}

TEST(Dither, BadLuminanceIsCountedAndShownSafely) {
  const Eotf eotf = default_display().eotf;
  const std::vector<float> in{NAN, -1.0f, 1e9f, 0.0f, 10.0f, INFINITY};
  std::vector<std::uint8_t> out(in.size());
  EXPECT_EQ(dither_to_8bit(in, 6, 1, eotf, 0, out), 4u);  // NaN, negative, two above peak
  EXPECT_EQ(out[0], 0);
  EXPECT_EQ(out[1], 0);
  EXPECT_EQ(out[2], 255);
  EXPECT_EQ(out[3], 0);
  EXPECT_EQ(out[5], 255);
  std::vector<std::uint8_t> small(2);
  EXPECT_THROW(dither_to_8bit(in, 6, 1, eotf, 0, small), std::invalid_argument);
}

// Every kernel against the portable rows, byte for byte and in its count of bad pixels: smooth
// ramps (the window rows' blocks), noise over and beyond the range with NaN and infinities (their
// fallback), every code's own light and the exact top and bottom, widths that leave tails, and a
// measured table whose codes crowd (more than one code to a search bucket).
class DitherKernels : public ::testing::TestWithParam<DitherKernel> {};

TEST_P(DitherKernels, GiveThePortableBytes) {
  const DitherKernel kernel = GetParam();
  if (!dither_kernel_available(kernel)) {
    GTEST_SKIP() << "this CPU lacks the kernel's instructions";
  }
  const std::vector<Eotf> eotfs{default_display().eotf,
                                Eotf::gamma(2.6, CandelaPerM2(0.5), CandelaPerM2(30.0)),
                                Eotf::table({{0.0, 0.05}, {0.5, 0.0501}, {0.6, 3.0}, {1.0, 48.0}})};
  std::uint64_t state = 0x9E3779B97F4A7C15ull;
  const auto uniform = [&state] {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(state >> 11) * 0x1.0p-53;
  };
  for (const Eotf& eotf : eotfs) {
    const double bottom = eotf.black().value(), top = eotf.peak().value();
    for (const int w : {1, 7, 31, 32, 33, 64, 200, 1001}) {
      const int h = 5;
      std::vector<std::vector<float>> frames(4,
                                             std::vector<float>(static_cast<std::size_t>(w * h)));
      for (int i = 0; i < w * h; ++i) {
        const double f = static_cast<double>(i % w) / w;
        frames[0][i] = static_cast<float>(bottom + (top - bottom) * f * f);     // smooth ramp
        frames[1][i] = static_cast<float>(-0.1 * top + 1.3 * top * uniform());  // noise
        frames[2][i] =
            static_cast<float>(eotf.luminance(static_cast<double>(i % 256) / 255.0).value());
        frames[3][i] = static_cast<float>(bottom + (top - bottom) * std::pow(f, 3.0) +
                                          (i % w > w / 2 ? 0.3 * top : 0.0));  // ramp with an edge
      }
      frames[1][0] = NAN, frames[1][w * h - 1] = INFINITY, frames[1][w * h / 2] = -INFINITY;
      frames[2][0] = static_cast<float>(top), frames[2][w * h - 1] = static_cast<float>(bottom);
      for (std::size_t k = 0; k < frames.size(); ++k) {
        std::vector<std::uint8_t> portable(frames[k].size()), other(frames[k].size());
        for (const std::uint64_t frame : {0ull, 17ull}) {
          const std::size_t bad_portable =
              dither_to_8bit(frames[k], w, h, eotf, frame, portable, DitherKernel::portable);
          const std::size_t bad_other = dither_to_8bit(frames[k], w, h, eotf, frame, other, kernel);
          EXPECT_EQ(bad_other, bad_portable) << "frame kind " << k << ", width " << w;
          EXPECT_EQ(other, portable) << "frame kind " << k << ", width " << w;
        }
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Kernels, DitherKernels,
                         ::testing::Values(DitherKernel::avx2, DitherKernel::avx512),
                         [](const ::testing::TestParamInfo<DitherKernel>& kernel_info) {
                           return kernel_info.param == DitherKernel::avx2 ? std::string("avx2")
                                                                          : std::string("avx512");
                         });

TEST(Dither, AutomaticIsTheWidestKernelAndGivesItsBytes) {
  const Eotf eotf = default_display().eotf;
  std::vector<float> ramp(4096);
  for (std::size_t i = 0; i < ramp.size(); ++i)
    ramp[i] = 0.02f + 19.9f * static_cast<float>(i) / 4096.0f;
  std::vector<std::uint8_t> a(ramp.size()), b(ramp.size());
  dither_to_8bit(ramp, 64, 64, eotf, 3, a);
  dither_to_8bit(ramp, 64, 64, eotf, 3, b, DitherKernel::portable);
  EXPECT_EQ(a, b);
  EXPECT_TRUE(dither_kernel_available(DitherKernel::portable));
}

// The preview's table of codes against the inverse EOTF rounded (preview_code, which calls
// Eotf::drive for each value): every float within 64 ulps of each code's boundary (the luminance
// of drive (c - 1/2) / 255), 100 000 values log-uniform over 1e-5..1e4 cd/m², and zero, negative
// and non-finite values — one at a time and as a row (the AVX-512 counts where the CPU has them);
// on a gamma display, a steep one and a measured table.
TEST(Preview, CodesAreTheInverseEotfRounded) {
  const Eotf eotfs[] = {
      default_display().eotf, Eotf::gamma(2.6, CandelaPerM2(0.001), CandelaPerM2(300.0)),
      Eotf::table({{0.0, 0.05}, {0.2, 0.3}, {0.5, 2.0}, {0.8, 9.0}, {1.0, 16.0}})};
  std::uint64_t state = 0x9E3779B97F4A7C15ull;
  const auto uniform = [&state] {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(state >> 11) * 0x1.0p-53;
  };
  for (const Eotf& eotf : eotfs) {
    const PreviewCodes codes(eotf);
    std::vector<float> values;
    for (int c = 1; c < 256; ++c) {
      const auto at = std::bit_cast<std::uint32_t>(
          static_cast<float>(eotf.luminance((c - 0.5) / 255.0).value()));
      for (std::uint32_t u = at - 64; u <= at + 64; ++u) values.push_back(std::bit_cast<float>(u));
    }
    for (int k = 0; k < 100000; ++k) {
      values.push_back(static_cast<float>(std::pow(10.0, -5.0 + 9.0 * uniform())));
    }
    for (const float v :
         {0.0f, -0.0f, -1.0f, std::numeric_limits<float>::quiet_NaN(),
          std::numeric_limits<float>::infinity(), -std::numeric_limits<float>::infinity(),
          std::numeric_limits<float>::max(), std::numeric_limits<float>::denorm_min()}) {
      values.push_back(v);
    }
    // One value at a time, and a row (every other byte, as into interleaved video).
    std::vector<std::uint8_t> row(2 * values.size());
    codes.row(values.data(), row.data(), values.size(), 2);
    std::size_t differ = 0, differ_row = 0;
    const std::size_t checked = values.size();
    for (std::size_t k = 0; k < values.size(); ++k) {
      const std::uint8_t want = preview_code(eotf, values[k]);
      differ += codes(values[k]) != want;
      differ_row += row[2 * k] != want;
    }
    EXPECT_EQ(differ_row, 0u) << "of " << checked;
    EXPECT_EQ(differ, 0u) << "of " << checked;
    // Both ends of the range: black shows as 0, the peak and above as 255.
    EXPECT_EQ(codes(static_cast<float>(eotf.black().value())), 0);
    EXPECT_EQ(codes(static_cast<float>(eotf.peak().value()) * 2.0f), 255);
  }
}

// RGB video: each channel's codes are dither_to_8bit's of that channel's values (the frame's XYZ
// through the display's matrix, channel_row) through that channel's EOTF, the same threshold a
// pixel; a neutral frame on a D65 display gives R = G = B = the grey video's code. Odd widths leave
// the vector interleave a tail (and a wide row's last part short); a display with its own channel
// EOTFs and a DCI white takes the general path everywhere.
TEST(Dither, RgbVideoIsEachChannelsOwnDither) {
  DisplayProfile wide = default_display();
  wide.primaries = dci_p3_primaries();
  wide.channel_eotfs = {Eotf::gamma(2.4, CandelaPerM2(0.02), CandelaPerM2(20.0)), wide.eotf,
                        Eotf::gamma(1.9, CandelaPerM2(0.02), CandelaPerM2(20.0))};
  for (const DisplayProfile& d : {default_display(), wide}) {
    // 1100: a coloured row goes in parts of 512 pixels, the last one short.
    for (const int w : {64, 101, 1100}) {
      const int h = 40;
      HdrFrame f(w, h, 40.0, 20.0);
      for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) f.at(x, y) = 0.05f + 0.19f * static_cast<float>((x + y) % 97);
      }
      const Chroma red = Chroma::of({0.62, 0.33});
      const std::span<float> cx = f.chroma_x_for_rows(h / 2, h), cz = f.chroma_z_for_rows(h / 2, h);
      for (int y = h / 2; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
          const std::size_t i = static_cast<std::size_t>(y) * w + x;
          cx[i] = 0.5f * f.luminance()[i] * red.x, cz[i] = 0.5f * f.luminance()[i] * red.z;
        }
      }
      std::vector<std::uint8_t> rgb(3 * static_cast<std::size_t>(w) * h);
      (void)dither_to_rgb8(f, d, 9, rgb);
      const VideoColourMap map = VideoColourMap::of(d.colour_space());
      for (int c = 0; c < 3; ++c) {
        std::vector<float> values(static_cast<std::size_t>(w) * h);
        for (int y = 0; y < h; ++y)
          channel_row(f, map, c, y, &values[static_cast<std::size_t>(y) * w]);
        std::vector<std::uint8_t> codes(values.size());
        (void)dither_to_8bit(values, w, h, d.channel_eotf(c), 9, codes);
        std::size_t differ = 0;
        for (std::size_t i = 0; i < codes.size(); ++i) differ += rgb[3 * i + c] != codes[i];
        EXPECT_EQ(differ, 0u) << "channel " << c << ", width " << w;
      }
    }
  }
  // Neutral on the default display: the grey video's codes on all three channels.
  const DisplayProfile d = default_display();
  HdrFrame f(77, 9, 40.0, 20.0);
  for (std::size_t i = 0; i < f.luminance().size(); ++i)
    f.luminance()[i] = 0.03f * static_cast<float>(i % 500);
  std::vector<std::uint8_t> grey(f.luminance().size()), rgb(3 * grey.size());
  (void)dither_to_8bit(f.luminance(), 77, 9, d.eotf, 4, grey);
  (void)dither_to_rgb8(f, d, 4, rgb);
  for (std::size_t i = 0; i < grey.size(); ++i) {
    ASSERT_EQ(rgb[3 * i], grey[i]);
    ASSERT_EQ(rgb[3 * i + 1], grey[i]);
    ASSERT_EQ(rgb[3 * i + 2], grey[i]);
  }
}

// The colour video's kernels against the portable rows, byte for byte and in their count: a smooth
// coloured ramp (the one-pass rows through the windows), rows of noise with NaN and values out of
// range (blocks handed on, and streams that stop paying for the windows and take them up again),
// coloured rows of no chroma and neutral rows, widths that leave a tail, on a D65 display sharing
// one EOTF and on a DCI-white display with an EOTF a channel.
TEST_P(DitherKernels, GiveThePortableRgbVideo) {
  const DitherKernel kernel = GetParam();
  if (!dither_kernel_available(kernel)) {
    GTEST_SKIP() << "this CPU lacks the kernel's instructions";
  }
  DisplayProfile wide = default_display();
  wide.primaries = dci_p3_primaries();
  wide.channel_eotfs = {Eotf::gamma(2.4, CandelaPerM2(0.02), CandelaPerM2(20.0)), wide.eotf,
                        Eotf::gamma(1.9, CandelaPerM2(0.02), CandelaPerM2(20.0))};
  DisplayProfile p3 = default_display();
  p3.primaries = display_p3_primaries();
  std::uint64_t state = 0x2545F4914F6CDD1Dull;
  const auto uniform = [&state] {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<float>(static_cast<double>(state >> 11) * 0x1.0p-53);
  };
  const Chroma yellow = Chroma::of({0.555, 0.428}), blue = Chroma::of({0.17, 0.10});
  for (const DisplayProfile& d : {p3, wide}) {
    for (const int w : {1, 15, 16, 33, 200, 1100}) {
      const int h = 48;
      HdrFrame f(w, h, 40.0, 20.0);
      // Rows from 40 down stay neutral (no chroma planes' rows).
      const std::span<float> cx = f.chroma_x_for_rows(0, 40), cz = f.chroma_z_for_rows(0, 40);
      for (int y = 0; y < h; ++y) {
        const bool noise = y >= 8 && y < 24, neutral = y % 5 == 4;
        for (int x = 0; x < w; ++x) {
          const std::size_t i = static_cast<std::size_t>(y) * w + x;
          const float ramp = 0.03f + 12.0f * static_cast<float>(x) / static_cast<float>(w);
          const float l = noise ? -1.0f + 24.0f * uniform() : ramp;
          f.luminance()[i] = l;
          const Chroma& c = x % 300 < 150 ? yellow : blue;
          const float share = neutral ? 0.0f : 0.3f;
          if (y < 40) cx[i] = share * l * c.x, cz[i] = share * l * c.z;
        }
      }
      if (w > 20) f.luminance()[static_cast<std::size_t>(10 * w + 3)] = NAN;
      std::vector<std::uint8_t> portable(3 * static_cast<std::size_t>(w) * h), other(portable);
      const std::size_t bad_portable = dither_to_rgb8(f, d, 5, portable, DitherKernel::portable);
      const std::size_t bad_other = dither_to_rgb8(f, d, 5, other, kernel);
      EXPECT_EQ(bad_other, bad_portable) << "width " << w;
      EXPECT_EQ(other, portable) << "width " << w;
    }
  }
}

}  // namespace
}  // namespace caligo::raster
