// Scenes: the light palette and the lights of an airport, generated from a compact runway
// description or listed one by one, from TOML (docs/scene-format.md) or the embedded default.
#pragma once

#include <array>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "caligo/core/ephemeris.hpp"
#include "caligo/core/lightpoint.hpp"
#include "caligo/core/units.hpp"

namespace caligo {

class SceneError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Approach lighting systems (docs/scene-format.md's layout table gives each one's stations,
// bars and flashers with their sources: FAA AC 150/5340-30, ICAO Annex 14 Vol. I ch. 5).
enum class ApproachSystem {
  none,
  alsf2,
  alsf1,
  malsr,
  ssalr,
  ssalf,
  sals,
  malsf,
  mals,
  odals,
  rail,
  calvert,   // ICAO CAT I, distance-coded centreline with crossbars
  calvert2,  // the same with the CAT II/III inner 300 m (side rows, barrettes)
};
enum class EdgeLighting { none, hirl, mirl, lirl };
enum class Reil { none, unidirectional, omnidirectional };
std::string_view to_string(ApproachSystem a);
std::string_view to_string(EdgeLighting e);
std::string_view to_string(Reil r);
// By the names to_string gives; std::invalid_argument listing the names otherwise.
ApproachSystem parse_approach_system(std::string_view text);
EdgeLighting parse_edge_lighting(std::string_view text);

// The lighting that serves aircraft landing on one end of a runway.
struct RunwayEndLighting {
  std::string designator;  // "28", "28L"
  ApproachSystem approach = ApproachSystem::none;
  EdgeLighting edge = EdgeLighting::hirl;
  std::optional<Metres> centreline_spacing;  // 15 m or 30 m, or none
  bool touchdown_zone = false;
  bool threshold_bar = true;
  bool end_bar = true;
  Reil reil = Reil::none;
  bool papi = false;  // a 4-unit PAPI on the left, abeam the glide path's origin
  // The landing threshold lies this far in from the runway's physical end: the edge lights
  // before it show red toward the approach, the threshold bar and the approach lights start at it.
  Metres displaced_threshold{0.0};
};

struct RunwayDescription {
  double centre_east_m = 0.0, centre_north_m = 0.0;  // runway centre, airport frame
  double heading_deg = 0.0;                          // true heading when landing on `first`
  Metres length{3000.0};
  Metres width{45.0};
  Metres elevation{0.0};  // of the runway surface, above the airport reference point's datum
  RunwayEndLighting first;
  RunwayEndLighting second;  // the reciprocal end
};

// Where a landing end is: what the eye placement and the reports need.
struct RunwayEnd {
  std::string designator;
  double threshold_east_m = 0.0, threshold_north_m = 0.0, elevation_m = 0.0;
  double heading_deg = 0.0;        // landing direction
  Metres length{0.0}, width{0.0};  // the whole runway's, end to end
  // The threshold lies this far from the runway's physical end (behind it along the landing
  // direction): the runway's surface starts there.
  double displaced_threshold_m = 0.0;
  // Palette index of this end's runway edge lights (white), the lights an RVR instrument
  // assumes; none when the end has no edge lights.
  std::optional<std::uint32_t> edge_definition;
};

// The generator's runway edge-light spacing (Annex 14: at most 60 m on instrument runways).
inline constexpr Metres kEdgeLightSpacing{60.0};

struct Scene {
  std::string name;
  // The geodetic origin of the east-north-up frame (WGS-84, elevation above mean sea level): the
  // airport reference point. The frame is the plane tangent to the ellipsoid there, its y axis
  // true north; runway headings are true headings in it (geodesy/geodesy.hpp converts).
  Observer origin;
  std::vector<LightDefinition> definitions;
  std::vector<LightPoint> lights;
  std::vector<RunwayEnd> runway_ends;
  std::vector<std::string> step_groups;  // names of the intensity-step circuits, by index

  // Validates every definition and light; std::invalid_argument naming the first problem.
  void validate() const;
};

// The index of the runway end with this designator in scene.runway_ends, if there is one.
std::optional<std::size_t> find_runway_end(const Scene& scene, std::string_view designator);

// The lights of one runway, both ends, appended to `scene` (ICAO Annex 14 / FAA layouts and their
// published intensities; docs/scene-format.md lists every spacing and intensity used).
void add_runway_lighting(Scene& scene, const RunwayDescription& runway);

// The lighting objects of an airport beside its runways (apt.dat's row 21): approach slope
// indicators and runway guard lights, placed by the point they are given at.
struct LightingObject {
  enum class Type {
    papi_left,       // PAPI-4L: four units in a bar on the runway's left, the runway to its right
    papi_right,      // PAPI-4R: on the right, the runway to its left
    vasi,            // a two-bar VASI: downwind and upwind bars of 2 units each side of the point
    tricolour_vasi,  // one unit showing amber above, green on, red below the glide path
    runway_guard,    // a pair of alternating yellow flashers
  };
  Type type = Type::papi_left;
  double east_m = 0.0, north_m = 0.0, up_m = 0.0;  // the object's centre, on the ground
  double heading_deg = 0.0;                        // true heading of the approach it serves
  double glide_path_deg = 3.0;
};
void add_lighting_object(Scene& scene, const LightingObject& object);

// An aerodrome beacon's colours (apt.dat's row 18).
enum class BeaconType { land, seaplane, heliport, military };
void add_beacon(Scene& scene, BeaconType type, double east_m, double north_m, double up_m);

// Lights along a taxiway line (apt.dat's line lighting types 101-108).
enum class TaxiwayLights {
  centreline,           // green, both ways
  edge,                 // blue, omnidirectional
  hold_short,           // yellow, one way, across the taxiway
  hold_short_pulsing,   // the same, pulsing
  ils_critical,         // alternating green and yellow centreline (ILS critical area)
  danger_edge,          // red edge lights
  centreline_one_way,   // green, one way
  lead_off_centreline,  // alternating green and yellow lead-off centreline
};
// The spacing of each kind along its line (docs/scene-format.md).
[[nodiscard]] Metres taxiway_light_spacing(TaxiwayLights type);
// Lights spaced along a polyline of east-north-up points (the first at its start, then every
// spacing along its length); one-way lights face the left of the line as drawn.
void add_taxiway_lights(Scene& scene, TaxiwayLights type,
                        const std::vector<std::array<double, 3>>& polyline);

// A scene file's text (docs/scene-format.md); errors name the file, line and key.
Scene parse_scene(std::string_view toml_text, const std::string& source_name);
Scene load_scene(const std::string& path);
// The scene as a scene file that parse_scene reads back to the same scene, bit for bit: its
// origin, circuits, every definition, every light and every runway end, listed.
std::string write_scene_toml(const Scene& scene);

// The embedded default: a 3000 m × 45 m CAT III runway 28/10 with ALSF-2, HIRL, 15 m centreline
// and touchdown-zone lights on 28, and MALSR on 10.
Scene default_scene();
std::string_view default_scene_toml();

}  // namespace caligo
