#pragma once

#include <vector>

#include "caligo/core/view.hpp"
#include "caligo/raster/display.hpp"

namespace caligo::emulator::test {

// Side-by-side channels, each a display of `d`.
inline std::vector<Channel> channels_for(const raster::DisplayProfile& d, int count) {
  std::vector<Channel> ch = side_by_side_channels(count, d.horizontal_fov_deg);
  for (Channel& c : ch) {
    c.width_px = d.width_px, c.height_px = d.height_px, c.vertical_fov_deg = d.vertical_fov_deg();
  }
  return ch;
}

}  // namespace caligo::emulator::test
