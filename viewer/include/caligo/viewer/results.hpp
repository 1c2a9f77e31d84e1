// The viewer's script results in the one vocabulary (core/result.hpp): each action's line that
// `caligo view --script` prints on stdout (docs/viewer.md lists the keys).
#pragma once

#include "caligo/core/result.hpp"
#include "caligo/viewer/viewer.hpp"

namespace caligo::viewer {

// The overlay: time, mode, RVR set and seen, the farthest light seen of each kind, the lights
// drawn, seen and on each path, the emulation's time.
Result overlay_result(const Overlay& o);

// A pick: where, and of the light found its kind, path, range, illuminance, V, what the display
// delivered and showed, its splat or dwell and its offset from the pick.
Result pick_result(const Pick& p);

// One action's line: t_s, line, action, its pick, screenshot or file, an error, `lights` (the
// dump-lights file, which the caller writes) and the overlay after it.
Result event_result(const ViewerEvent& e);

}  // namespace caligo::viewer
