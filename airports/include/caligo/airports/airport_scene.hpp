// An apt.dat airport as a caligo scene: its runways, lighting objects, beacons and taxiway lines
// laid out by the core generator (core/scene.hpp, docs/scene-format.md's layout table) in the
// east-north-up frame about the airport's reference point, through GeographicLib's WGS-84
// (geodesy/geodesy.hpp). docs/apt-dat.md says which code gives which lights.
//
// Each light is set on the ground it stands on: the ellipsoid's surface at the airport's
// elevation, which falls below the frame's plane as d²/2R (0.7 m at 3 km).
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "caligo/airports/apt_dat.hpp"
#include "caligo/core/scene.hpp"

namespace caligo::airports {

// What a scene option names: `PATH:ICAO[:RUNWAY]` or `PATH:*` (every airport within a radius).
struct AptSceneName {
  std::string path;
  std::string icao;  // "*" for every airport within the radius
  std::string runway;
};
// Whether `option` names an apt.dat scene (a path ending .dat or .dat.gz, then ':'), and its
// parts; std::invalid_argument for one that does but is malformed.
std::optional<AptSceneName> parse_apt_scene_name(std::string_view option);

// The airport's scene. `in_use_end`, when given, is the runway end the eye and the instrument
// take: its runway's two ends are listed first, it before its reciprocal. std::invalid_argument
// for an airport without a land runway or reference point, or an end it does not have.
Scene airport_scene(const AptAirport& airport, const std::string& in_use_end = {});

// Many airports in one scene about `origin` (the scene's elevation the nearest airport's);
// runway end designators become "ICAO/16L".
Scene airports_scene(const std::vector<AptAirport>& airports, LatLon origin);

// Opens the file the name gives and builds its scene: one airport, or every one within
// `radius_m` of `centre` for "*". AptDatError or std::invalid_argument.
Scene load_apt_scene(const AptSceneName& name, std::optional<LatLon> centre = std::nullopt,
                     double radius_m = 0.0);

}  // namespace caligo::airports
