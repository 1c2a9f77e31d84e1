// Channels side by side: a visual system's channels (each a display of one profile, w × h) as one
// image, channel k in columns [k w, (k + 1) w) — how caligo writes a multi-channel frame's PNG
// video, its OpenEXR layers and its previews (docs/image-formats.md), and reads one back
// (surface_images_side_by_side, renderer.hpp).
#pragma once

#include <algorithm>
#include <cstddef>
#include <span>
#include <vector>

namespace caligo::raster {

// Copies a channel's h rows of w values into its place (column x0) of an image dst_w values wide
// (for interleaved RGB, w, dst_w and x0 count values: 3 a pixel).
template <class T>
void blit(std::span<const T> src, int w, int h, std::vector<T>& dst, int dst_w, int x0) {
  for (int y = 0; y < h; ++y) {
    std::copy_n(src.begin() + static_cast<std::ptrdiff_t>(y) * w, w,
                dst.begin() + static_cast<std::ptrdiff_t>(y) * dst_w + x0);
  }
}

// `channels` (each h rows of w values) side by side in one image of channels.size() × w values a
// row.
template <class T, class Channels>
std::vector<T> side_by_side(const Channels& channels, int w, int h) {
  const auto n = static_cast<int>(std::size(channels));
  std::vector<T> out(static_cast<std::size_t>(w) * static_cast<std::size_t>(n) *
                     static_cast<std::size_t>(h));
  int k = 0;
  for (const auto& c : channels) blit<T>(std::span<const T>(c), w, h, out, w * n, w * k++);
  return out;
}

}  // namespace caligo::raster
