// The lightpoint scheduler's results in the one vocabulary (core/result.hpp): `caligo schedule`'s
// summary and its --dump-lights file (docs/command-line.md lists the keys).
#pragma once

#include <array>
#include <span>

#include "caligo/core/result.hpp"
#include "caligo/core/scheduler.hpp"
#include "caligo/core/view.hpp"

namespace caligo {

// A distance per light kind (the farthest light visible, or seen, of each), by the kinds' names.
Result farthest_result(const std::array<double, kLightKindCount>& farthest_m);

// One light as scheduled: id, kind, range, intensity, illuminance, V, screen place, size, path,
// channel.
Result scheduled_light_result(const ScheduledLight& l);

// A frame's counts, cull radius (and the draw ratio it was cut at), farthest visible light of each
// kind and, per channel (named by `channels`, the scheduler's), its lists' sizes and calligraphic
// time against its budget.
Result schedule_result(const FrameSchedule& frame, std::span<const Channel> channels,
                       double draw_visibility_ratio);

// Every light drawn (raster and calligraphic, every channel) in id order.
Result scheduled_lights_result(const FrameSchedule& frame);

}  // namespace caligo
