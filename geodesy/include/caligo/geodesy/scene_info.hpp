// Where a scene lies on the earth, in the one vocabulary (core/result.hpp): `caligo scene info`.
#pragma once

#include "caligo/core/result.hpp"
#include "caligo/core/scene.hpp"

namespace caligo::geodesy {

// The scene's WGS-84 origin; its runways (designators, geodesic length and true heading from
// physical end to physical end, width) with each end in the scene frame and as latitude and
// longitude; its lights, by kind; its definitions and circuits.
Result scene_info_result(const Scene& scene);

}  // namespace caligo::geodesy
