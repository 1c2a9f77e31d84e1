#include "caligo/emulator/frame_files.hpp"

#include "caligo/raster/dither.hpp"
#include "caligo/raster/side_by_side.hpp"

namespace caligo::emulator {
namespace {

// One quantity of every channel side by side.
template <class F>
std::vector<float> channels_side_by_side(const EmulatedFrame& f, F&& pixels) {
  std::vector<std::span<const float>> channels;
  for (const ChannelEmulation& c : f.channels) channels.push_back(pixels(c));
  return raster::side_by_side<float>(channels, f.channels.front().composite.width(),
                                     f.channels.front().composite.height());
}

}  // namespace

std::vector<std::uint8_t> preview_rgb8(const EmulatedFrame& f,
                                       const raster::DisplayProfile& display) {
  std::vector<std::vector<std::uint8_t>> channels;
  for (const ChannelEmulation& c : f.channels) {
    channels.push_back(raster::preview_rgb8(c.composite, display));
  }
  return raster::side_by_side<std::uint8_t>(channels, 3 * f.channels.front().composite.width(),
                                            f.channels.front().composite.height());
}

void write_emulated_frame(const EmulatedFrame& f, const raster::DisplayProfile& display,
                          std::vector<raster::ExrNamedAttribute> attributes, const std::string& exr,
                          const std::string& png) {
  const int w = f.channels.front().composite.width() * static_cast<int>(f.channels.size());
  const int h = f.channels.front().composite.height();
  if (!exr.empty()) {
    const std::vector<float> composite =
        channels_side_by_side(f, [](const ChannelEmulation& c) { return c.composite.luminance(); });
    const std::vector<float> dark =
        channels_side_by_side(f, [](const ChannelEmulation& c) { return c.dark.luminance(); });
    std::vector<std::vector<float>> xs, zs;
    for (const ChannelEmulation& c : f.channels) {
      std::vector<float> cx(c.composite.luminance().size()), cz(c.composite.luminance().size());
      c.composite.tristimulus_xz(cx, cz);
      xs.push_back(std::move(cx)), zs.push_back(std::move(cz));
    }
    const int cw = f.channels.front().composite.width();
    const std::vector<float> x = raster::side_by_side<float>(xs, cw, h);
    const std::vector<float> z = raster::side_by_side<float>(zs, cw, h);
    const raster::ExrLayer layers[] = {
        {"composite.X", x}, {"composite.Y", composite}, {"composite.Z", z}, {"dark.Y", dark}};
    attributes.push_back({"caligo.mode", std::string(to_string(f.mode))});
    attributes.push_back({"caligo.channels", static_cast<double>(f.channels.size())});
    raster::write_exr(exr, w, h, layers, attributes);
  }
  if (!png.empty()) raster::write_png_rgb8(png, w, h, preview_rgb8(f, display));
}

}  // namespace caligo::emulator
