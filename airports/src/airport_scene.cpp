#include "caligo/airports/airport_scene.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

#include "caligo/core/units.hpp"
#include "caligo/geodesy/geodesy.hpp"

namespace caligo::airports {
namespace {

constexpr int kBezierSteps = 16;  // straight pieces a curved segment is laid along
constexpr double kAirportReachM =
    30e3;  // the farthest an airport's point may lie from its reference

std::string at_line(const AptAirport& a, std::size_t line) {
  return "airport " + a.icao + " (line " + std::to_string(line) + ")";
}

ApproachSystem approach_of(int code) {
  static constexpr ApproachSystem kByCode[] = {
      ApproachSystem::none,    ApproachSystem::alsf1,    ApproachSystem::alsf2,
      ApproachSystem::calvert, ApproachSystem::calvert2, ApproachSystem::ssalr,
      ApproachSystem::ssalf,   ApproachSystem::sals,     ApproachSystem::malsr,
      ApproachSystem::malsf,   ApproachSystem::mals,     ApproachSystem::odals,
      ApproachSystem::rail};
  return code >= 0 && code <= 12 ? kByCode[code] : ApproachSystem::none;
}

EdgeLighting edge_of(int code) {
  switch (code) {
    case 1:
      return EdgeLighting::lirl;
    case 2:
      return EdgeLighting::mirl;
    case 3:
      return EdgeLighting::hirl;
    default:
      return EdgeLighting::none;
  }
}

Reil reil_of(int code) {
  return code == 1 ? Reil::omnidirectional : (code == 2 ? Reil::unidirectional : Reil::none);
}

std::optional<TaxiwayLights> taxiway_of(int code) {
  switch (code) {
    case 101:
      return TaxiwayLights::centreline;
    case 102:
      return TaxiwayLights::edge;
    case 103:
      return TaxiwayLights::hold_short;
    case 104:
      return TaxiwayLights::hold_short_pulsing;
    case 105:
      return TaxiwayLights::ils_critical;
    case 106:
      return TaxiwayLights::danger_edge;
    case 107:
      return TaxiwayLights::centreline_one_way;
    case 108:
      return TaxiwayLights::lead_off_centreline;
    default:
      return std::nullopt;
  }
}

double wrap360(double deg) {
  double d = std::fmod(deg, 360.0);
  return d < 0.0 ? d + 360.0 : d;
}

using Enu = std::array<double, 3>;

// An airport's points in the scene's frame, each at most kAirportReachM from its reference
// point: a point farther (a mistyped coordinate) is refused, naming its row's line, before it can
// lay lights across a continent.
struct AirportFrame {
  const geodesy::SceneFrame& frame;
  const AptAirport& a;
  double ground_height_m;
  Enu centre;
  AirportFrame(const geodesy::SceneFrame& f, const AptAirport& airport)
      : frame(f), a(airport), ground_height_m(feet(airport.elevation_ft).value()) {
    const LatLon ref = *a.reference();
    centre = frame.to_scene({ref.lat_deg, ref.lon_deg, ground_height_m});
  }
  [[nodiscard]] Enu at(const LatLon& p, std::size_t line) const {
    const Enu q = frame.to_scene({p.lat_deg, p.lon_deg, ground_height_m});
    const double d = std::hypot(q[0] - centre[0], q[1] - centre[1]);
    if (!(d <= kAirportReachM)) {
      char what[96];
      std::snprintf(what, sizeof what, ": a point %.1f km from the airport's reference point",
                    d / 1000.0);
      throw std::invalid_argument(at_line(a, line) + what + " (the most is 30 km)");
    }
    return q;
  }
  // A point set on the ground below it: the frame's plane there lifted or lowered to the
  // ellipsoid's surface at the airport's elevation, its height above the ground kept.
  void drape(double& east, double& north, double& up) const {
    const geodesy::GeodeticPoint g = frame.to_geodetic(east, north, 0.0);
    const Enu p = frame.to_scene({g.lat_deg, g.lon_deg, ground_height_m + up});
    east = p[0], north = p[1], up = p[2];
  }
};

// A land runway: each end's position in the frame, the runway between them, its lighting.
void add_runway(Scene& scene, const AirportFrame& at, const AptRunway& r,
                const std::string& prefix) {
  const AptAirport& a = at.a;
  const Enu p1 = at.at(r.ends[0].position, r.line), p2 = at.at(r.ends[1].position, r.line);
  const double de = p2[0] - p1[0], dn = p2[1] - p1[1];
  RunwayDescription d;
  d.centre_east_m = (p1[0] + p2[0]) / 2.0;
  d.centre_north_m = (p1[1] + p2[1]) / 2.0;
  d.heading_deg = wrap360(std::atan2(de, dn) / kDeg);
  d.length = Metres(std::hypot(de, dn));
  d.width = Metres(r.width_m);
  d.elevation = Metres(0.0);  // set on the ground below
  const bool precision = r.ends[0].touchdown_zone_lights || r.ends[1].touchdown_zone_lights ||
                         r.ends[0].approach_lighting == 2 || r.ends[1].approach_lighting == 2 ||
                         r.ends[0].approach_lighting == 4 || r.ends[1].approach_lighting == 4;
  for (int k = 0; k < 2; ++k) {
    const AptRunwayEnd& e = r.ends[static_cast<std::size_t>(k)];
    RunwayEndLighting& out = k == 0 ? d.first : d.second;
    out.designator = prefix + e.designator;
    out.approach = approach_of(e.approach_lighting);
    out.edge = edge_of(r.edge_lights);
    // Centreline lights 15 m apart on a CAT II/III runway (touchdown zone lights or a CAT II/III
    // approach system on either end), 30 m on others (Annex 14 5.3.12.5).
    if (r.centreline_lights) out.centreline_spacing = Metres(precision ? 15.0 : 30.0);
    out.touchdown_zone = e.touchdown_zone_lights;
    out.threshold_bar = out.end_bar = r.edge_lights != 0;
    out.reil = reil_of(e.reil);
    out.displaced_threshold = Metres(e.displaced_threshold_m);
  }
  try {
    add_runway_lighting(scene, d);
  } catch (const std::invalid_argument& error) {
    throw std::invalid_argument(at_line(a, r.line) + ": runway " + r.ends[0].designator + "/" +
                                r.ends[1].designator + ": " + error.what());
  }
}

// A lighting object (row 21): the approach's heading is the object's orientation.
void add_object(Scene& scene, const AirportFrame& at, const AptLightingObject& o) {
  const AptAirport& a = at.a;
  LightingObject object;
  switch (o.type) {
    case 1:
      object.type = LightingObject::Type::vasi;
      break;
    case 2:
      object.type = LightingObject::Type::papi_left;
      break;
    case 3:
      object.type = LightingObject::Type::papi_right;
      break;
    case 5:
      object.type = LightingObject::Type::tricolour_vasi;
      break;
    case 6:
      object.type = LightingObject::Type::runway_guard;
      break;
    default:
      return;  // 4: the Space Shuttle's PAPI (deprecated), and codes to come
  }
  const Enu p = at.at(o.position, o.line);
  object.east_m = p[0], object.north_m = p[1], object.up_m = 0.0;
  object.heading_deg = wrap360(o.orientation_deg);
  // A path of 0 (runway guards carry none) takes the standard 3°.
  object.glide_path_deg = o.glide_path_deg == 0.0 ? 3.0 : o.glide_path_deg;
  try {
    add_lighting_object(scene, object);
  } catch (const std::invalid_argument& error) {
    throw std::invalid_argument(at_line(a, o.line) + ": " + error.what());
  }
}

// A point of a lit chain at `t` along the cubic Bezier p0 p1 p2 p3.
Enu bezier(const Enu& p0, const Enu& p1, const Enu& p2, const Enu& p3, double t) {
  const double u = 1.0 - t;
  Enu q{};
  for (int k = 0; k < 3; ++k) {
    q[k] =
        u * u * u * p0[k] + 3.0 * u * u * t * p1[k] + 3.0 * u * t * t * p2[k] + t * t * t * p3[k];
  }
  return q;
}

// A chain's lit segments (pavements, lines, boundaries): consecutive segments of one lighting
// type make one run of lights.
void add_lit_chain(Scene& scene, const AirportFrame& at, const AptChain& c, std::size_t line) {
  const std::size_t n = c.nodes.size();
  const std::size_t segments = c.closed ? n : (n > 0 ? n - 1 : 0);
  std::vector<Enu> run;
  int run_type = 0;
  const auto flush = [&] {
    if (const auto type = taxiway_of(run_type); type && run.size() >= 2) {
      add_taxiway_lights(scene, *type, run);
    }
    run.clear();
  };
  for (std::size_t i = 0; i < segments; ++i) {
    const AptNode& from = c.nodes[i];
    const AptNode& to = c.nodes[(i + 1) % n];
    if (from.lighting != run_type) {
      flush();
      run_type = from.lighting;
    }
    if (run_type == 0) continue;
    const Enu p0 = at.at(from.position, line), p3 = at.at(to.position, line);
    if (run.empty()) run.push_back(p0);
    if (!from.control && !to.control) {
      run.push_back(p3);
      continue;
    }
    // The node's control point leads out of it; the next node's is mirrored about that node to
    // lead into it.
    const Enu p1 = from.control ? at.at(*from.control, line) : p0;
    Enu p2 = p3;
    if (to.control) {
      const Enu q = at.at(*to.control, line);
      for (int k = 0; k < 3; ++k) p2[k] = 2.0 * p3[k] - q[k];
    }
    for (int s = 1; s <= kBezierSteps; ++s) {
      run.push_back(bezier(p0, p1, p2, p3, static_cast<double>(s) / kBezierSteps));
    }
  }
  flush();
}

// One airport's lights into `scene`, in the frame about the scene's origin.
void add_airport(Scene& scene, const geodesy::SceneFrame& frame, const AptAirport& a,
                 const std::string& prefix) {
  const AirportFrame at(frame, a);
  const std::size_t first_light = scene.lights.size(), first_end = scene.runway_ends.size();
  for (const AptRunway& r : a.runways) add_runway(scene, at, r, prefix);
  for (const AptLightingObject& o : a.lighting_objects) add_object(scene, at, o);
  for (const AptBeacon& b : a.beacons) {
    if (b.type == 0) continue;
    const Enu p = at.at(b.position, b.line);
    add_beacon(scene, static_cast<BeaconType>(b.type - 1), p[0], p[1], 0.0);
  }
  for (const AptFeature& f : a.features) {
    for (const AptChain& c : f.chains) add_lit_chain(scene, at, c, f.line);
  }
  // Every light and threshold set on the ground below it.
  for (std::size_t i = first_light; i < scene.lights.size(); ++i) {
    LightPoint& l = scene.lights[i];
    at.drape(l.east_m, l.north_m, l.up_m);
  }
  for (std::size_t i = first_end; i < scene.runway_ends.size(); ++i) {
    RunwayEnd& e = scene.runway_ends[i];
    at.drape(e.threshold_east_m, e.threshold_north_m, e.elevation_m);
  }
}

Observer origin_at(LatLon p, double elevation_m) {
  Observer o;
  o.latitude_deg = p.lat_deg;
  o.longitude_deg = p.lon_deg;
  o.elevation = Metres(elevation_m);
  return o;
}

}  // namespace

std::optional<AptSceneName> parse_apt_scene_name(std::string_view option) {
  std::size_t cut = std::string_view::npos;
  for (const std::string_view ending : {".dat.gz:", ".dat:"}) {
    const std::size_t at = option.rfind(ending);
    if (at != std::string_view::npos) {
      cut = at + ending.size() - 1;
      break;
    }
  }
  if (cut == std::string_view::npos) return std::nullopt;
  AptSceneName name;
  name.path = std::string(option.substr(0, cut));
  const std::string_view rest = option.substr(cut + 1);
  const std::size_t colon = rest.find(':');
  name.icao = std::string(rest.substr(0, colon));
  if (colon != std::string_view::npos) name.runway = std::string(rest.substr(colon + 1));
  if (name.icao.empty()) {
    throw std::invalid_argument("'" + std::string(option) + "': give PATH:ICAO[:RUNWAY] or PATH:*");
  }
  if (name.runway.find(':') != std::string::npos ||
      (colon != std::string_view::npos && name.runway.empty())) {
    throw std::invalid_argument(
        "'" + std::string(option) +
        "': after PATH:ICAO only one runway end may follow (PATH:ICAO:16L)");
  }
  if (name.icao == "*" && !name.runway.empty()) {
    throw std::invalid_argument("'" + std::string(option) +
                                "': PATH:* takes no runway (give --runway ICAO/END)");
  }
  return name;
}

Scene airport_scene(const AptAirport& airport, const std::string& in_use_end) {
  const std::optional<LatLon> ref = airport.reference();
  if (!ref) {
    throw std::invalid_argument("airport " + airport.icao +
                                " has neither a land runway (row 100) nor a datum (1302 "
                                "datum_lat/datum_lon) to place it by");
  }
  Scene scene;
  scene.name = airport.icao + " " + airport.name + " (apt.dat)";
  scene.origin = origin_at(*ref, feet(airport.elevation_ft).value());
  const geodesy::SceneFrame frame(scene.origin);
  add_airport(scene, frame, airport, "");
  if (scene.lights.empty()) {
    throw std::invalid_argument("airport " + airport.icao + " has no lights caligo draws");
  }
  for (std::size_t i = 0; i < scene.runway_ends.size(); ++i) {
    for (std::size_t j = i + 1; j < scene.runway_ends.size(); ++j) {
      if (scene.runway_ends[i].designator == scene.runway_ends[j].designator) {
        throw std::invalid_argument("airport " + airport.icao + " has two runway ends " +
                                    scene.runway_ends[i].designator);
      }
    }
  }
  if (!in_use_end.empty()) {
    const std::optional<std::size_t> k = find_runway_end(scene, in_use_end);
    if (!k) {
      std::string ends;
      for (const RunwayEnd& e : scene.runway_ends)
        ends += (ends.empty() ? "" : ", ") + e.designator;
      throw std::invalid_argument("airport " + airport.icao + " has no runway end '" + in_use_end +
                                  "' (its ends: " + ends + ")");
    }
    // Ends come in pairs (a runway's first end, then its reciprocal): the in-use one's pair goes
    // first, it before its reciprocal.
    const std::size_t pair = *k - *k % 2;
    RunwayEnd chosen = scene.runway_ends[*k], other = scene.runway_ends[*k ^ 1U];
    scene.runway_ends.erase(scene.runway_ends.begin() + static_cast<std::ptrdiff_t>(pair),
                            scene.runway_ends.begin() + static_cast<std::ptrdiff_t>(pair + 2));
    scene.runway_ends.insert(scene.runway_ends.begin(), {std::move(chosen), std::move(other)});
  }
  return scene;
}

Scene airports_scene(const std::vector<AptAirport>& airports, LatLon origin) {
  Scene scene;
  scene.name = std::to_string(airports.size()) + " airports (apt.dat)";
  // The scene's ground at the nearest airport's elevation.
  double nearest = INFINITY, elevation_m = 0.0;
  for (const AptAirport& a : airports) {
    const std::optional<LatLon> ref = a.reference();
    if (!ref) continue;
    const double d =
        geodesy::geodesic_inverse(origin.lat_deg, origin.lon_deg, ref->lat_deg, ref->lon_deg)
            .length_m;
    if (d < nearest) nearest = d, elevation_m = feet(a.elevation_ft).value();
  }
  scene.origin = origin_at(origin, elevation_m);
  const geodesy::SceneFrame frame(scene.origin);
  for (const AptAirport& a : airports) {
    if (a.reference()) add_airport(scene, frame, a, a.icao + "/");  // one with no place: left out
  }
  if (scene.step_groups.empty()) scene.step_groups = default_scene().step_groups;
  return scene;
}

Scene load_apt_scene(const AptSceneName& name, std::optional<LatLon> centre, double radius_m) {
  if (name.icao != "*") return airport_scene(find_airport(name.path, name.icao), name.runway);
  if (!centre || !(radius_m > 0.0)) {
    throw std::invalid_argument(name.path +
                                ":*: every airport around a point needs --within "
                                "DISTANCE --of LAT,LON");
  }
  const std::vector<AptAirport> found = airports_within(name.path, *centre, radius_m);
  Scene scene = airports_scene(found, *centre);
  if (scene.lights.empty()) {
    char where[96];
    std::snprintf(where, sizeof where, "%.0f m of %.6f, %.6f", radius_m, centre->lat_deg,
                  centre->lon_deg);
    throw std::invalid_argument(name.path + ": no lit airport within " + where + " (" +
                                std::to_string(found.size()) + " airport(s) found)");
  }
  return scene;
}

}  // namespace caligo::airports
