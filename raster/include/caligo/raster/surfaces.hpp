// The built-in surface renderer: what a channel sees of the ground, the runways with their
// markings, verification targets and the sky, through fog, exact per pixel.
//
// Every pixel casts a ray (or n × n rays, averaged) from the eye through its image-plane position
// and shades what it meets in closed form:
//   Lambertian surfaces: L0 = ρ E / π (E on the horizontal, E / 2 on vertical targets: a uniform
//   overcast sky lights a vertical surface with half the horizontal illuminance);
//   fog, Koschmieder with airlight: L = L0 exp(-σ d) + L_h (1 - exp(-σ d)), d the ray's length;
//   in fog with height, exp(-τ) with τ the ray's optical depth through the profile (the airlight
//   σ(z) L_h gathered along the ray integrates to L_h (1 - exp(-τ)) for any σ(z));
//   the sky: L_h, the horizon luminance (in fog the sky is a uniform overcast).
// A black target at the RVR then has contrast exactly exp(-σ_k R) = 0.05 against the horizon.
//
// Markings follow the FAA precision-runway pattern (AC 150/5340-1M) with the dimensions listed
// in docs/surfaces.md; each landing end paints its own half of the runway.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "caligo/core/fog_profile.hpp"
#include "caligo/core/scene.hpp"
#include "caligo/core/units.hpp"
#include "caligo/core/view.hpp"
#include "caligo/raster/framebuffer.hpp"

namespace caligo::raster {

// Diffuse reflectances (0..1).
struct SurfaceMaterials {
  double ground = 0.15;   // grass and soil
  double runway = 0.12;   // weathered asphalt
  double marking = 0.60;  // white runway paint
  void validate() const;  // each in [0, 1]; std::invalid_argument naming the field
};

// A vertical rectangle standing on the ground, facing `facing_deg` (the true heading its front
// looks toward): what an RVR instrument's black target or a visibility board is.
struct VerificationTarget {
  double east_m = 0.0, north_m = 0.0;  // centre of its base
  double facing_deg = 0.0;
  double width_m = 10.0, height_m = 10.0;
  double reflectance = 0.0;
};

// The lighting of one frame, in the units of the frame being rendered (scene-referred cd/m² and
// lx, or the display's after the tone map).
struct SurfaceLighting {
  Lux ambient{0.0};           // horizontal illuminance on the ground
  CandelaPerM2 horizon{0.0};  // L_h: the sky, and the airlight of an infinitely long path
  PerMetre sigma{0.0};        // extinction coefficient
  // Fog with height (heights above `fog_ground_up_m`); none: `sigma` everywhere.
  std::optional<FogProfile> fog{};
  double fog_ground_up_m = 0.0;
  void validate() const;  // all finite and >= 0, the profile valid; std::invalid_argument
};

struct PixelAt {
  int x = 0, y = 0;
};

// The runway designation glyphs the markings paint: 0-9, then L, C, R (the glyph indices of
// RunwayHalf), 3 × 5 blocks, five rows each from the top, bit 2 the left column.
std::span<const std::uint8_t, 65> runway_glyph_rows();

class SurfaceRenderer {
 public:
  struct RunwayHalf {            // one landing end's half of a runway
    double east_m, north_m;      // threshold
    double along[2], across[2];  // unit vectors (east, north): landing direction, to its right
    double length_m, width_m;
    int letter = -1;          // side letter glyph (L, C, R) or -1
    std::vector<int> number;  // designation digits, left to right
  };

  // The runways are taken from the scene's landing ends; the ground plane lies at the first
  // end's elevation (0 m without runways).
  explicit SurfaceRenderer(const Scene& scene, SurfaceMaterials materials = {},
                           std::vector<VerificationTarget> targets = {});

  // Fills `frame` (its resolution and fields of view are the channel's) with the channel's view
  // from `eye`. `samples` rays per axis per pixel (1..8), on a regular grid inside the pixel.
  void render(HdrFrame& frame, const ViewBasis& view, const EyePoint& eye,
              const SurfaceLighting& lighting, int samples = 1) const;

  // Pixels `at` of that frame alone, into out[k] (out.size() == at.size()), the same bits as
  // `render` gives them: what a host needs under a few calligraphic lights when it renders no
  // video.
  void pixels(const ImagePlane& plane, const ViewBasis& view, const EyePoint& eye,
              const SurfaceLighting& lighting, std::span<const PixelAt> at, std::span<float> out,
              int samples = 1) const;

  // The luminance seen along world direction `dir` (any length) from `eye`.
  [[nodiscard]] CandelaPerM2 luminance(const EyePoint& eye, const double dir[3],
                                       const SurfaceLighting& lighting) const;

  // The reflectance of the ground at (east, north): runway, marking or ground.
  [[nodiscard]] double ground_reflectance(double east_m, double north_m) const;

  [[nodiscard]] double ground_elevation_m() const { return ground_up_m_; }
  // What a renderer elsewhere (the viewer's GPU path) needs to draw the same surfaces: the
  // runway halves in the order they are tested (the first that holds a point paints it).
  [[nodiscard]] const std::vector<RunwayHalf>& runway_halves() const { return halves_; }
  [[nodiscard]] const SurfaceMaterials& materials() const { return materials_; }
  [[nodiscard]] std::size_t targets() const { return targets_.size(); }

 private:
  [[nodiscard]] double marking_or_runway(const RunwayHalf& h, double a, double c) const;
  struct Rays;
  // Shades rays 0..n-1 of `rays` (their directions set) into rays.out.
  void shade_rays(const EyePoint& eye, const SurfaceLighting& lit, Rays& rays, std::size_t n) const;
  // Pixels x0 .. x0 + count - 1 of row y into out[0 .. count - 1].
  void row(const ImagePlane& plane, const ViewBasis& view, const EyePoint& eye,
           const SurfaceLighting& lighting, int y, int x0, int count, int samples, Rays& rays,
           float* out) const;

  SurfaceMaterials materials_;
  std::vector<VerificationTarget> targets_;
  std::vector<RunwayHalf> halves_;
  double ground_up_m_ = 0.0;
};

}  // namespace caligo::raster
