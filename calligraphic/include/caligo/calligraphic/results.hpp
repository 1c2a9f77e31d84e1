// The calligraphic path's results in the one vocabulary (core/result.hpp): `caligo calligraphic`'s
// per-channel fields and `caligo ilda info` (docs/command-line.md lists the keys).
#pragma once

#include <string>

#include "caligo/calligraphic/display_list.hpp"
#include "caligo/calligraphic/ilda.hpp"
#include "caligo/calligraphic/projector.hpp"
#include "caligo/core/result.hpp"

namespace caligo::calligraphic {

// Each point of a field in beam order: its light, DAC codes, intensity code and what the code
// carries (lx, the projector's encoding), each gun's share.
Result field_points_result(const Field& f, const CalligraphicProjector& projector);

// One channel's field: its name, counts, budget and time spent (slew, settle, dwell), code range,
// the ordering's improving moves and its points (field_points_result).
Result field_result(const std::string& channel, const Field& f,
                    const CalligraphicProjector& projector);

// What an ILDA file holds: its frames, points, blanked points, format (one, or the list of
// those met) and palette size.
Result ilda_file_result(const std::string& path, const IldaFile& file);

}  // namespace caligo::calligraphic
