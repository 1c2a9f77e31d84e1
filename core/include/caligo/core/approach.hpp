// The aircraft on the approach: where the pilot's eye is when the main wheels are at a height on
// the glide path, what the nose hides, and the visual ground segment the model world gives there.
//
// Geometry in the vertical plane of the extended centreline: `along` from the landing threshold
// in the landing direction (negative before it), heights above the runway end. The glide-slope
// antenna flies the glide path, a straight line at γ (3°) through its origin `origin_m` past the
// threshold (the ILS reference point's projection, the aiming point here: 1000 ft). The body
// offsets of the eye and the antenna from the main wheels turn with the pitch θ:
//   Δalong = f cos θ − u sin θ,   Δup = f sin θ + u cos θ.
// The cockpit cut-off is the lowest line of sight over the nose, `cutoff_deg` below the body's
// longitudinal axis, so δ = cutoff − θ below the horizontal; the visual ground segment starts
// where that line meets the ground, h_eye / tan δ ahead of the eye.
//
// The far end (docs/qtg.md): the farthest ground point ahead on the centreline within the model
// world's visual range from the eye along the slant line of sight — Allard's law for a light of
// the RVR instrument's intensity at the frame's threshold, or Koschmieder's (τ = −ln C_t),
// whichever reaches farther, as the instrument reports the greater of the two ranges. In a
// homogeneous atmosphere that slant range is the RVR itself, so the far end lies
// √(RVR² − h_eye²) ahead of the eye; in fog with height the optical depth of each slant line
// decides it.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>

#include "caligo/core/conditions.hpp"
#include "caligo/core/scene.hpp"
#include "caligo/core/view.hpp"

namespace caligo {

// A point of the airframe relative to the main wheels' lowest point, in body axes at zero
// pitch: forward along the longitudinal axis, up perpendicular to it (metres).
struct BodyOffset {
  double forward_m = 0.0, up_m = 0.0;
};

struct AircraftGeometry {
  std::string name = "narrow-body (representative)";
  // Representative of a 737/A320-class twin with the gear down, not any type's certified data:
  // a qualification test uses the manufacturer's figures (docs/aircraft-format.md).
  BodyOffset eye{16.5, 4.9};                  // the pilot's design eye point
  BodyOffset glide_slope_antenna{18.0, 3.6};  // the antenna the glide path is flown on
  double approach_pitch_deg = 2.5;            // nose up on the glide path
  double cutoff_deg = 20.0;                   // over the nose, below the longitudinal axis
  void validate() const;                      // std::invalid_argument naming the field
};

class AircraftError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// aircraft.toml (docs/aircraft-format.md); AircraftError with "file:line: key ..." otherwise.
AircraftGeometry parse_aircraft(std::string_view text, const std::string& source);
AircraftGeometry load_aircraft(const std::string& path);
// The file that reads back to `a` exactly.
std::string aircraft_toml(const AircraftGeometry& a);

struct ApproachPosition {
  double wheel_height_m = 0.0, eye_height_m = 0.0, antenna_height_m = 0.0;  // above the runway
  double eye_along_m = 0.0, antenna_along_m = 0.0, wheels_along_m = 0.0;    // from the threshold
  double glide_path_deg = kGlidePathDeg;
  double cutoff_depression_deg = 0.0;  // the over-the-nose line below the horizontal
  double near_ahead_m = 0.0;           // where that line meets the ground, ahead of the eye
  // The eye in the world, heading down the runway, pitched with the aircraft.
  EyePoint eye;
};

// The aircraft with its main wheels `wheel_height` above the runway and its glide-slope antenna
// on the glide path. std::invalid_argument when the geometry admits no such position (a wheel
// height <= 0, a cut-off line that never meets the ground).
ApproachPosition approach_position(const RunwayEnd& end, const AircraftGeometry& aircraft,
                                   Metres wheel_height, double glide_path_deg = kGlidePathDeg,
                                   double origin_m = kAimingPointM);

struct VisualGroundSegment {
  double near_ahead_m = 0.0, far_ahead_m = 0.0;  // ground distance ahead of the eye
  double near_along_m = 0.0, far_along_m = 0.0;  // from the threshold
  double far_slant_m = 0.0;                      // the far end's slant range from the eye
  GoverningLaw far_law = GoverningLaw::allard;   // which law gives the far end
  [[nodiscard]] double length_m() const { return far_ahead_m - near_ahead_m; }
};

// The computed segment at `position` under `conditions` (its atmosphere, E_t and the
// instrument's light); `options` says whether Koschmieder's range counts (the FAA cut-off).
VisualGroundSegment visual_ground_segment(const ApproachPosition& position,
                                          const Conditions& conditions,
                                          const InstrumentOptions& options = {});

}  // namespace caligo
