// Raster stages on a 1920 × 1200 frame, each against a floor measured in the same run. Colour
// video against a plain float-RGB → 8-bit conversion (issue 19 asks <= 2×).
// Video: tone map + calibration + dither against a plain, vectorised float → 8-bit conversion of
// the same frame (issue 5 asks <= 2×), on a synthetic steep gradient and on a rendered frame of the
// default airport in day fog. Lightpoints: 10 000 splats (issue 5 asks <= 1 ms) against the
// memory traffic of the same footprints. Each dither kernel (the same bytes) on the gradient and
// on white noise, the window rows' worst case. With OpenCV's photo module installed
// (libopencv-photo-dev), cv::Tonemap on the rendered frame as a peer from outside.
// Run (random interleaving evens out the machine's drift between benchmarks):
//   build/release/bench/caligo_raster_bench --benchmark_min_time=0.2
//     --benchmark_repetitions=6 --benchmark_enable_random_interleaving=true
//     --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "caligo/raster/dither.hpp"
#include "caligo/raster/framebuffer.hpp"
#include "caligo/raster/renderer.hpp"
#include "caligo/raster/surfaces.hpp"

#ifdef CALIGO_BENCH_OPENCV
#include <opencv2/core.hpp>
#include <opencv2/photo.hpp>
#endif

namespace {

using namespace caligo;

struct Frame {
  static constexpr int kW = 1920, kH = 1200;
  std::vector<float> luminance = std::vector<float>(kW * kH);
  std::vector<std::uint8_t> out = std::vector<std::uint8_t>(kW * kH);
  Frame() {
    for (int y = 0; y < kH; ++y) {
      for (int x = 0; x < kW; ++x) {
        // Fog and sky from 0.05 to 15 cd/m², a smooth gradient with some structure.
        luminance[y * kW + x] =
            static_cast<float>(0.05 + 15.0 * (0.5 + 0.5 * std::sin(x * 0.003 + y * 0.002)) *
                                          (static_cast<double>(y) / kH));
      }
    }
  }
};
Frame& frame() {
  static Frame f;
  return f;
}

// A real frame: the default airport's surfaces in day fog (RVR 550 m), 300 m before the
// threshold, through the display's tone map — smooth fog and sky, runway markings and ground.
struct RenderedFrame {
  std::vector<float> scene = std::vector<float>(Frame::kW * Frame::kH);
  std::vector<float> display = std::vector<float>(Frame::kW * Frame::kH);
  double scale = 0.0;
  RenderedFrame() {
    const Scene airport = default_scene();
    const raster::SurfaceRenderer surfaces(airport);
    Channel ch;
    ch.width_px = Frame::kW, ch.height_px = Frame::kH;
    ch.vertical_fov_deg = vertical_fov_deg();
    raster::HdrFrame f(Frame::kW, Frame::kH, 60.0, ch.vertical_fov_deg);
    const EyePoint eye = eye_on_approach(airport.runway_ends.front(), Metres(300.0));
    const Lux e(2000.0);
    const raster::DisplayProfile d = raster::default_display();
    surfaces.render(f, channel_basis(eye, ch), eye,
                    {e, CandelaPerM2(3.0 * e.value() / (7.0 * kPi)), PerMetre(3.0 / 550.0)});
    std::copy(f.luminance().begin(), f.luminance().end(), scene.begin());
    scale = raster::tone_map_scale(raster::display_tone_map(d), e);
    raster::scene_to_display(scene, scale, d.eotf.black().value(), display);
  }
  static double vertical_fov_deg() {
    return 2.0 * std::atan(std::tan(kPi / 6.0) * Frame::kH / Frame::kW) * 180.0 / kPi;
  }
};
RenderedFrame& rendered() {
  static RenderedFrame f;
  return f;
}

void BM_CalibrationAndDither_Rendered(benchmark::State& state) {
  Frame& f = frame();
  const RenderedFrame& r = rendered();
  const raster::Eotf eotf = raster::default_display().eotf;
  std::uint64_t n = 0;
  for (auto _ : state) {
    raster::dither_to_8bit(r.display, Frame::kW, Frame::kH, eotf, n++, f.out);
    benchmark::DoNotOptimize(f.out.data());
  }
}
BENCHMARK(BM_CalibrationAndDither_Rendered)->Unit(benchmark::kMillisecond);

void BM_ToneMapCalibrationAndDither_Rendered(benchmark::State& state) {
  Frame& f = frame();
  const RenderedFrame& r = rendered();
  const raster::DisplayProfile d = raster::default_display();
  std::vector<float> shown(r.scene.size());
  std::uint64_t n = 0;
  for (auto _ : state) {
    raster::scene_to_display(r.scene, r.scale, d.eotf.black().value(), shown);
    raster::dither_to_8bit(shown, Frame::kW, Frame::kH, d.eotf, n++, f.out);
    benchmark::DoNotOptimize(f.out.data());
  }
}
BENCHMARK(BM_ToneMapCalibrationAndDither_Rendered)->Unit(benchmark::kMillisecond);

// The floor: n floats to n bytes, scaled, rounded and clamped. Local pointers: the byte stores
// cannot alias the vectors' own pointers, so the compiler vectorises the loop as it would any
// careful plain conversion.
void plain_float_to_8bit(benchmark::State& state, const float* __restrict in,
                         std::uint8_t* __restrict out, std::size_t n) {
  for (auto _ : state) {
    for (std::size_t i = 0; i < n; ++i) {
      const float v = in[i] * (255.0f / 20.0f) + 0.5f;
      out[i] = static_cast<std::uint8_t>(v > 255.0f ? 255.0f : v);
    }
    benchmark::DoNotOptimize(out);
    benchmark::ClobberMemory();
  }
}

void BM_PlainFloatTo8bit_Floor(benchmark::State& state) {
  Frame& f = frame();
  plain_float_to_8bit(state, f.luminance.data(), f.out.data(), f.luminance.size());
}
BENCHMARK(BM_PlainFloatTo8bit_Floor)->Unit(benchmark::kMillisecond);

void BM_CalibrationAndDither(benchmark::State& state) {
  Frame& f = frame();
  const raster::Eotf eotf = raster::default_display().eotf;
  std::uint64_t n = 0;
  for (auto _ : state) {
    raster::dither_to_8bit(f.luminance, Frame::kW, Frame::kH, eotf, n++, f.out);
    benchmark::DoNotOptimize(f.out.data());
  }
}
BENCHMARK(BM_CalibrationAndDither)->Unit(benchmark::kMillisecond);

// Each dither kernel on the same gradient (every one gives the same bytes), and the worst case
// for the window rows: white noise over the display's range, where every block leaves its window.
const std::vector<float>& gradient() {
  return frame().luminance;
}
const std::vector<float>& noise() {
  static const std::vector<float> v = [] {
    std::vector<float> n(static_cast<std::size_t>(Frame::kW) * Frame::kH);
    std::uint64_t s = 1;
    for (float& x : n) {
      s = s * 6364136223846793005ull + 1442695040888963407ull;
      x = 0.02f + 19.98f * static_cast<float>(s >> 40) * 0x1.0p-24f;
    }
    return n;
  }();
  return v;
}
void BM_Dither_Kernel(benchmark::State& state, const std::vector<float>& (*image)(),
                      raster::DitherKernel kernel) {
  if (!raster::dither_kernel_available(kernel)) {
    state.SkipWithError("this CPU lacks the kernel's instructions");
    return;
  }
  const std::vector<float>& in = image();
  Frame& f = frame();
  const raster::Eotf eotf = raster::default_display().eotf;
  std::uint64_t n = 0;
  for (auto _ : state) {
    raster::dither_to_8bit(in, Frame::kW, Frame::kH, eotf, n++, f.out, kernel);
    benchmark::DoNotOptimize(f.out.data());
  }
}
BENCHMARK_CAPTURE(BM_Dither_Kernel, gradient_portable, gradient, raster::DitherKernel::portable)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Dither_Kernel, gradient_avx2, gradient, raster::DitherKernel::avx2)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Dither_Kernel, gradient_avx512, gradient, raster::DitherKernel::avx512)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Dither_Kernel, noise_avx2, noise, raster::DitherKernel::avx2)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Dither_Kernel, noise_avx512, noise, raster::DitherKernel::avx512)
    ->Unit(benchmark::kMillisecond);

// The whole video stage of the raster path: the tone map's scale with the display's toe, then
// calibration and dither (what RasterRenderer runs after the surfaces and lights).
void BM_ToneMapCalibrationAndDither(benchmark::State& state) {
  Frame& f = frame();
  const raster::DisplayProfile d = raster::default_display();
  std::vector<float> shown(f.luminance.size());
  std::uint64_t n = 0;
  for (auto _ : state) {
    raster::scene_to_display(f.luminance, 0.8, d.eotf.black().value(), shown);
    raster::dither_to_8bit(shown, Frame::kW, Frame::kH, d.eotf, n++, f.out);
    benchmark::DoNotOptimize(f.out.data());
  }
}
BENCHMARK(BM_ToneMapCalibrationAndDither)->Unit(benchmark::kMillisecond);

// Colour (issue 19 asks <= 2x the floor below): the same gradient as a colour frame, every pixel
// of every row coloured (the chroma of a light inside P3, on a Display P3 display: the worst case,
// each channel its own values and dither), through the tone map, the display's XYZ -> RGB, each
// channel's EOTF and dither into interleaved RGB video; and the rendered day-fog frame, neutral
// (R = G = B, one dither a row). The floor: a plain vectorised float-RGB -> 8-bit conversion of
// the same pixels (3 floats a pixel in, 3 bytes out).
struct ColourFrame {
  raster::HdrFrame scene{Frame::kW, Frame::kH, 60.0, 38.58};
  raster::HdrFrame display{Frame::kW, Frame::kH, 60.0, 38.58};
  raster::HdrFrame neutral{Frame::kW, Frame::kH, 60.0, 38.58};
  raster::DisplayProfile profile = raster::default_display();
  std::vector<std::uint8_t> video =
      std::vector<std::uint8_t>(3 * std::size_t{Frame::kW} * Frame::kH);
  std::vector<float> rgb = std::vector<float>(3 * std::size_t{Frame::kW} * Frame::kH);
  ColourFrame() {
    profile.primaries = display_p3_primaries();
    const Frame& f = frame();
    std::copy(f.luminance.begin(), f.luminance.end(), scene.luminance().begin());
    const raster::Chroma c = raster::Chroma::of(nominal_chromaticity(SignalColour::yellow));
    const std::span<float> cx = display.chroma_x_for_rows(0, Frame::kH);
    const std::span<float> cz = display.chroma_z_for_rows(0, Frame::kH);
    for (std::size_t i = 0; i < f.luminance.size(); ++i) {
      // The chroma of a colour at a fifth of the pixel's light (a light over fog).
      cx[i] = 0.2f * f.luminance[i] * c.x, cz[i] = 0.2f * f.luminance[i] * c.z;
      for (int k = 0; k < 3; ++k)
        rgb[3 * i + k] = f.luminance[i] * (0.9f + 0.1f * static_cast<float>(k));
    }
    const RenderedFrame& r = rendered();
    std::copy(r.scene.begin(), r.scene.end(), neutral.luminance().begin());
  }
};
ColourFrame& colour_frame() {
  static ColourFrame f;
  return f;
}

void BM_RgbToneMapCalibrationAndDither(benchmark::State& state) {
  ColourFrame& f = colour_frame();
  std::uint64_t n = 0;
  for (auto _ : state) {
    raster::scene_to_display(f.scene.luminance(), 0.8, f.profile.eotf.black().value(),
                             f.display.luminance());
    raster::dither_to_rgb8(f.display, f.profile, n++, f.video);
    benchmark::DoNotOptimize(f.video.data());
  }
}
BENCHMARK(BM_RgbToneMapCalibrationAndDither)->Unit(benchmark::kMillisecond);

void BM_RgbToneMapCalibrationAndDither_RenderedNeutral(benchmark::State& state) {
  ColourFrame& f = colour_frame();
  const raster::DisplayProfile d = raster::default_display();
  raster::HdrFrame shown(Frame::kW, Frame::kH, 60.0, 38.58);
  std::uint64_t n = 0;
  for (auto _ : state) {
    raster::scene_to_display(f.neutral.luminance(), rendered().scale, d.eotf.black().value(),
                             shown.luminance());
    raster::dither_to_rgb8(shown, d, n++, f.video);
    benchmark::DoNotOptimize(f.video.data());
  }
}
BENCHMARK(BM_RgbToneMapCalibrationAndDither_RenderedNeutral)->Unit(benchmark::kMillisecond);

void BM_PlainFloatRgbTo8bit_Floor(benchmark::State& state) {
  ColourFrame& f = colour_frame();
  plain_float_to_8bit(state, f.rgb.data(), f.video.data(), f.rgb.size());
}
BENCHMARK(BM_PlainFloatRgbTo8bit_Floor)->Unit(benchmark::kMillisecond);

// The emulated display's PNG preview (what `caligo emulate --png` and the demo write): the
// coloured frame's three channels through each one's inverse EOTF, rounded. Against the same
// codes found value by value with the EOTF's power (preview_code), in the same run.
void BM_PreviewRgb8(benchmark::State& state) {
  ColourFrame& f = colour_frame();
  for (auto _ : state) {
    std::vector<std::uint8_t> png = raster::preview_rgb8(f.display, f.profile);
    benchmark::DoNotOptimize(png.data());
  }
}
BENCHMARK(BM_PreviewRgb8)->Unit(benchmark::kMillisecond);

void BM_PreviewRgb8_PowerPerValue(benchmark::State& state) {
  ColourFrame& f = colour_frame();
  const raster::VideoColourMap map = raster::VideoColourMap::of(f.profile.colour_space());
  const auto w = static_cast<std::size_t>(f.display.width());
  std::vector<float> values(w);
  std::vector<std::uint8_t> png(3 * w * static_cast<std::size_t>(f.display.height()));
  for (auto _ : state) {
    for (int y = 0; y < f.display.height(); ++y) {
      for (int c = 0; c < 3; ++c) {
        raster::channel_row(f.display, map, c, y, values.data());
        for (std::size_t x = 0; x < w; ++x) {
          png[3 * (static_cast<std::size_t>(y) * w + x) + static_cast<std::size_t>(c)] =
              raster::preview_code(f.profile.channel_eotf(c), values[x]);
        }
      }
    }
    benchmark::DoNotOptimize(png.data());
  }
}
BENCHMARK(BM_PreviewRgb8_PowerPerValue)->Unit(benchmark::kMillisecond);

#ifdef CALIGO_BENCH_OPENCV
// A peer from outside: OpenCV's plain gamma tone map (cv::Tonemap, gamma 2.2: normalise by the
// frame's maximum, then the power) and its conversion to 8 bits, on the rendered day-fog frame
// as RGB (the operator takes three channels), one thread. Not the same operation — no threshold
// keeping, no display calibration, no dither — but the work a general library does for the step.
void BM_OpenCvTonemapGamma_Rendered(benchmark::State& state) {
  const RenderedFrame& r = rendered();
  cv::setNumThreads(1);
  const cv::Mat grey(Frame::kH, Frame::kW, CV_32FC1, const_cast<float*>(r.scene.data()));
  cv::Mat hdr, ldr, out;
  cv::merge(std::vector<cv::Mat>{grey, grey, grey}, hdr);
  const cv::Ptr<cv::Tonemap> tonemap = cv::createTonemap(2.2f);
  for (auto _ : state) {
    tonemap->process(hdr, ldr);
    ldr.convertTo(out, CV_8UC3, 255.0);
    benchmark::DoNotOptimize(out.data);
  }
}
BENCHMARK(BM_OpenCvTonemapGamma_Rendered)->Unit(benchmark::kMillisecond);
#endif

// 10 000 lightpoints into a 1920 × 1200, 60° channel (issue 5: <= 1 ms), at random sub-pixel
// positions over the whole frame (the worst case for the caches), with profiles drawn evenly
// from the channel's set (1 pixel up to 5′). The floor adds a constant to the same footprints:
// the memory traffic alone.
struct SplatLights {
  raster::HdrFrame frame{
      Frame::kW, Frame::kH, 60.0,
      2.0 * std::atan(std::tan(kPi / 6.0) * Frame::kH / Frame::kW) * 180.0 / kPi};
  raster::ProfileSet profiles{frame};
  struct Light {
    double x, y;
    const raster::PointSpreadProfile* p;
  };
  std::vector<Light> lights;
  SplatLights() {
    std::uint64_t s = 12345;
    const auto next = [&s] {  // splitmix64 → [0, 1)
      s += 0x9e3779b97f4a7c15ull;
      std::uint64_t z = s;
      z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
      z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
      return static_cast<double>((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
    };
    const auto count = static_cast<double>(profiles.profiles().size());
    for (int i = 0; i < 10000; ++i) {
      const auto k = static_cast<std::size_t>(next() * count);
      lights.push_back({next() * Frame::kW, next() * Frame::kH, &profiles.profiles()[k]});
    }
  }
};
SplatLights& splat_lights() {
  static SplatLights s;
  return s;
}

void BM_Splat10000Lights_Floor(benchmark::State& state) {
  SplatLights& s = splat_lights();
  const std::span<float> l = s.frame.luminance();
  for (auto _ : state) {
    for (const SplatLights::Light& light : s.lights) {
      const int r = light.p->radius_px();
      const int x0 = std::clamp(static_cast<int>(light.x) - r, 0, Frame::kW);
      const int x1 = std::clamp(static_cast<int>(light.x) + r + 1, 0, Frame::kW);
      const int y0 = std::clamp(static_cast<int>(light.y) - r, 0, Frame::kH);
      const int y1 = std::clamp(static_cast<int>(light.y) + r + 1, 0, Frame::kH);
      for (int y = y0; y < y1; ++y) {
        for (int x = x0; x < x1; ++x) l[static_cast<std::size_t>(y) * Frame::kW + x] += 1e-3f;
      }
    }
    benchmark::DoNotOptimize(l.data());
  }
}
BENCHMARK(BM_Splat10000Lights_Floor)->Unit(benchmark::kMillisecond);

void BM_Splat10000Lights(benchmark::State& state) {
  SplatLights& s = splat_lights();
  for (auto _ : state) {
    for (const SplatLights::Light& l : s.lights) raster::splat(s.frame, l.x, l.y, Lux(1e-6), *l.p);
    benchmark::DoNotOptimize(s.frame.luminance().data());
  }
  state.counters["profiles"] = static_cast<double>(s.profiles.profiles().size());
}
BENCHMARK(BM_Splat10000Lights)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
