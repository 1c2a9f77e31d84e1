#include "caligo/calligraphic/results.hpp"

#include <algorithm>

namespace caligo::calligraphic {

Result field_points_result(const Field& f, const CalligraphicProjector& projector) {
  const IntensityEncoding enc = projector.encoding();
  Result out = Result::array();
  for (const FieldPoint& p : f.points) {
    out.push_back({{"light_id", p.light_id},
                   {"dac_x", p.dac_x},
                   {"dac_y", p.dac_y},
                   {"code", p.code},
                   {"code_energy_lx", enc.energy(p.code)},
                   {"gun", {p.colour.gun[0], p.colour.gun[1], p.colour.gun[2]}}});
  }
  return out;
}

Result field_result(const std::string& channel, const Field& f,
                    const CalligraphicProjector& projector) {
  return {{"name", channel},
          {"points", f.points.size()},
          {"shed_to_raster", f.shed_to_raster.size()},
          {"outside_deflection", f.outside_deflection},
          {"clipped", f.clipped},
          {"budget_s", f.budget_s},
          {"used_s", f.used_s},
          {"slew_s", f.slew_s},
          {"settle_s", f.settle_s},
          {"dwell_s", f.dwell_s},
          {"min_code", f.min_code},
          {"max_code", f.max_code},
          {"improving_moves", f.improving_moves},
          {"field", field_points_result(f, projector)}};
}

Result ilda_file_result(const std::string& path, const IldaFile& file) {
  std::size_t points = 0, blanked = 0;
  Result formats = Result::array();
  for (const IldaFrame& fr : file.frames) {
    points += fr.points.size();
    for (const IldaPoint& p : fr.points) blanked += p.blanked ? 1 : 0;
    if (std::find(formats.begin(), formats.end(), fr.format) == formats.end()) {
      formats.push_back(fr.format);
    }
  }
  Result out;
  out["file"] = path;
  out["frames"] = file.frames.size();
  out["points"] = points;
  out["blanked"] = blanked;
  out["format"] = formats.size() == 1 ? formats[0] : formats;
  out["palette_colours"] = file.palette.size();
  return out;
}

}  // namespace caligo::calligraphic
