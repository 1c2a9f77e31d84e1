// The GPU raster path's shaders, built into the library from viewer/shaders/ (the same files are
// installed in share/caligo/shaders/ for an image generator to take).
#pragma once

#include <string_view>

namespace caligo::viewer {

// The text of shader `name` (e.g. "surfaces.frag"); ViewerError for a name there is none of.
std::string_view shader_source(std::string_view name);

}  // namespace caligo::viewer
