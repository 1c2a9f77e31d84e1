#pragma once

#include "caligo/host/frame_loop.hpp"
#include "cli_support.hpp"

namespace caligo::cli {

// One frame of a --log file (JSON Lines; docs/command-line.md, `caligo run`): the frame, its
// time, the eye, the conditions, the lights drawn by path, the farthest visible light of each
// kind, the field's beam time and the stage times.
Json frame_log_line(const host::LoopFrame& frame);

}  // namespace caligo::cli
