// The common lightpoint scheduler: for every light, every frame, its physical visibility and the
// display path that draws it.
//
// With FrameConditions::coalesce_rad, lights of a channel within that angle of each other are
// joined (single linkage) and a light is drawn, and counted visible, by its group's summed V.
//
// Per frame: cull by range (a uniform grid over the scene, so the cost follows the lights within
// reach, not the size of the database), by beam (seen from behind, nothing) and by frustum; then
// for each light the intensity toward the eye from its beam, E = I exp(-sigma R) / R² (Allard),
// the visibility ratio V = E / E_t(B), screen position, angular size (lens diameter / R) and
// flash state. Lights with V below the cull ratio are not drawn. Path: the definition's display
// mode and the channel's calligraphic capability; when a channel's calligraphic time budget is
// exceeded the least significant lights move to raster and are counted ("significance versus
// stress").
//
// Deterministic: the work is split into fixed runs of lights and joined in order, so the output
// is bit-identical whatever the thread count.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "caligo/core/fog_profile.hpp"
#include "caligo/core/instrument.hpp"
#include "caligo/core/lightpoint.hpp"
#include "caligo/core/scene.hpp"
#include "caligo/core/view.hpp"

namespace caligo {

struct FrameConditions {
  PerMetre sigma{0.0};         // >= 0; with `fog`, the extinction at the instrument's height
  Lux threshold{8e-7};         // E_t at the background B_w, > 0
  CircuitSteps light_steps{};  // the step of each circuit (step_group)
  LightStepTable step_table{};
  EyePoint eye{};
  double time_s = 0.0;  // frame start, for flash sequences (seconds on any fixed clock)
  double frame_s = 1.0 / 60.0;
  // Fog with height (core/fog_profile.hpp), heights above `fog_ground_up_m`: lights and surfaces
  // are then seen through the optical depth along each line of sight; none: `sigma` everywhere.
  std::optional<FogProfile> fog;
  double fog_ground_up_m = 0.0;
  // Flight visibility (docs/scheduler.md, "Lights that coalesce"): lights of a channel that fall
  // within this angle of each other (radians; 0: each light alone) are one point source of
  // their summed illuminance for the cull and the counts, as a pilot in flight sees a row of
  // distant lights as one; each keeps its own intensity and illuminance.
  double coalesce_rad = 0.0;

  // The optical depth along the straight line between two points at heights `from_up_m` and
  // `to_up_m` (world up), `range_m` apart: sigma × range, or the fog profile's closed form.
  [[nodiscard]] double optical_depth(double from_up_m, double to_up_m, double range_m) const;
  // The least extinction on any line between points no higher than `highest_up_m`: what bounds
  // how far a light can be seen.
  [[nodiscard]] PerMetre least_sigma(double highest_up_m) const;
};

struct SchedulerOptions {
  // Lights delivering less than this multiple of threshold are not drawn (1: the visible ones).
  double cull_visibility_ratio = 1.0;
  // Calligraphic cost per point until the calligraphic module times the field exactly: mean slew,
  // settle and dwell of a typical projector.
  double calligraphic_point_cost_s = 5e-6;
  int threads = 1;
  double grid_cell_m = 250.0;
};

enum class DisplayPath : std::uint8_t { raster, calligraphic };
std::string_view to_string(DisplayPath p);

// One light of a frame (single precision: 40 bytes, relative error below 1e-7).
struct ScheduledLight {
  std::uint32_t id;
  std::uint32_t definition;
  LightKind kind;
  DisplayPath path;
  std::uint16_t channel;
  float range_m;
  float intensity_cd;    // toward the eye, at the current step, from the beam
  float illuminance_lx;  // at the eye
  float visibility_ratio;
  float screen_x_px, screen_y_px;  // from the channel's top-left corner
  float angular_size_arcmin;
};

struct ChannelLights {
  // In the scheduler's order (grid cell, definition, id; the calligraphic lights' places in the
  // raster list refilled from its end): deterministic whatever the thread count.
  std::vector<ScheduledLight> raster;
  std::vector<ScheduledLight> calligraphic;
  int shed_to_raster = 0;  // calligraphic candidates moved by the budget
  double calligraphic_estimated_s = 0.0;
};

struct FrameCounts {
  int lights_total = 0;
  int evaluated = 0;  // within the grid cells that the cull radius reaches
  int in_view = 0;    // of those, inside a channel's frustum
  int visible = 0;    // in view, flash on, V >= 1
  int raster = 0;
  int calligraphic = 0;
  int shed_to_raster = 0;
  int flash_off = 0;  // in view and bright enough, but dark this frame
  int culled = 0;     // lights_total - raster - calligraphic
};

struct FrameSchedule {
  std::vector<ChannelLights> channels;
  FrameCounts counts;
  double cull_radius_m = 0.0;
  // Range of the farthest visible light of each kind (0 when none is visible).
  std::array<double, kLightKindCount> farthest_visible_m{};
};

class LightpointScheduler {
 public:
  // The scene and channels are validated (std::invalid_argument) and copied into the
  // scheduler's own layout: lights sorted into grid cells, and by definition within a cell.
  LightpointScheduler(const Scene& scene, std::vector<Channel> channels,
                      SchedulerOptions options = {});

  [[nodiscard]] FrameSchedule schedule(const FrameConditions& frame) const;
  // The same into `out`, reusing its lists' memory: the frame loop's form, which allocates
  // nothing once the lists have grown to the scene's needs.
  void schedule_into(const FrameConditions& frame, FrameSchedule& out) const;

  // The largest range at which any light of the scene could reach the cull ratio of threshold.
  [[nodiscard]] double cull_radius_m(const FrameConditions& frame) const;

  [[nodiscard]] const std::vector<Channel>& channels() const { return channels_; }

  // Reads every per-light array once and returns a checksum: the memory floor that a frame's
  // evaluation is measured against in bench/ (no arithmetic beyond the sum).
  [[nodiscard]] double read_all_light_arrays() const;
  [[nodiscard]] std::size_t light_count() const { return id_.size(); }

 private:
  struct Run {  // lights [begin, end) of one definition in one cell
    std::uint32_t begin, end, definition;
    double cell_x, cell_y;  // the cell's centre, world
  };
  // schedule_into's stages (scheduler.cpp): 0 the frame checked, 1 its per-definition and
  // per-channel constants and the runs in reach (begin_frame), 2 each run's lights evaluated
  // (evaluate_run, over threads), 3 the parts joined (join_parts), 4 each channel's budget.
  struct Frame;
  struct Part;
  struct Block;
  [[nodiscard]] Frame begin_frame(const FrameConditions& f, double cull_radius_m) const;
  [[nodiscard]] std::vector<Run> runs_in_reach(const EyePoint& eye, double radius_m) const;
  void evaluate_run(const Frame& w, const Run& run, Block& block, Part& part) const;
  void join_parts(const Frame& w, std::vector<Part>& parts, FrameSchedule& out) const;
  std::vector<LightDefinition> definitions_;
  std::vector<Channel> channels_;
  SchedulerOptions options_;
  // Lights, structure of arrays, in grid-cell order. Horizontal positions relative to the
  // centre of the light's cell (float keeps 15 µm over a 250 m cell), height absolute.
  std::vector<float> x_, y_, z_;
  std::vector<float> fx_, fy_, fz_, rx_, ry_, ux_, uy_, uz_;  // beam axes (right has no z)
  std::vector<float> flash_phase_;
  std::vector<std::uint32_t> id_;
  std::vector<LightKind> kind_;
  std::vector<Run> runs_;
  std::vector<std::uint32_t> cell_first_run_;       // size cells + 1
  std::vector<int> significance_;                   // by definition
  std::vector<std::uint8_t> calligraphic_allowed_;  // by definition: mode is not raster
  double grid_x0_ = 0, grid_y0_ = 0, cell_ = 250;
  double highest_up_m_ = 0.0;  // of any light
  int nx_ = 1, ny_ = 1;
};

}  // namespace caligo
