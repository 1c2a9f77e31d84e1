// The frame loop (`caligo run`, and `caligo send`: a fixed eye, one projector). Frame k is at
// t = k / rate: the eye of the trajectory at t, the conditions at t (the timeline's settings over
// the base inputs, the sky moving on with the clock a second at a time; the instrument model is run
// again only when a setting changed), the host frame of every channel with the previous frame's
// beam order, and each channel's display list committed to its projector once the projector has
// drawn the one before (its field clock paces the loop). Interrupted, it blanks every projector;
// otherwise it waits to see the last lists drawn.
#pragma once

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "caligo/core/conditions.hpp"
#include "caligo/host/hybrid_host.hpp"
#include "caligo/host/projector_link.hpp"
#include "caligo/host/timeline.hpp"

namespace caligo::host {

struct FrameLoopOptions {
  double rate_hz = 60.0;                       // (0, 1000]
  long long frames = 1;                        // >= 1
  bool realtime = false;                       // hold each frame to the rate's clock
  bool video = false;                          // render each frame's raster video
  std::chrono::milliseconds field_wait{50};    // longest wait to see the last list drawn
  std::chrono::milliseconds finish_wait{300};  // at the end, for the last lists
  void validate() const;                       // std::invalid_argument naming the field
};

// What each frame hands to the caller (for its log, video and progress).
struct LoopFrame {
  long long number = 0;
  double t_s = 0.0;
  EyePoint eye;
  const ConditionInputs* inputs = nullptr;
  const Conditions* conditions = nullptr;
  const HostFrame* frame = nullptr;
  double send_s = 0.0;  // commits and field-clock waits
};

struct LoopSummary {
  long long frames = 0;
  bool interrupted = false;
  LinkStats total;               // all projectors: counts summed, latencies the worst link's
  std::vector<LinkStats> links;  // by channel (zero for channels without a projector)
  struct Medians {               // median seconds per frame
    double schedule = 0.0, background = 0.0, field = 0.0, raster = 0.0, send = 0.0, frame = 0.0;
  } stage_s;
  double elapsed_s = 0.0;
  // Links that failed during the run (the others ran on), and blanking or finishing that failed.
  std::vector<std::string> link_errors;
};

// Commits each channel's display list to its projector (`links[k]`, null: none), each once its
// projector has been seen drawing the list before (at most `wait`). Returns the seconds it took.
double send_fields(std::span<const std::unique_ptr<FieldLink>> links, const HostFrame& frame,
                   std::chrono::milliseconds wait);

// The instructor's settings at t (seconds from the start) over the base inputs: the timeline's
// RVR, background and light step where it gives them; the sky moves on a second at a time.
ConditionInputs inputs_at(const ConditionInputs& base, const ConditionTimeline& timeline,
                          double t_s);

// Whether two inputs agree in every setting that changes during a run (RVR or MOR, background,
// light steps, time): when they do, the conditions resolved for one serve the other.
bool same_settings(const ConditionInputs& a, const ConditionInputs& b);

// At the end of a run: each link blanked (`blank`, an interrupted run) or its last lists seen
// drawn (at most `wait`); what failed, and the links that had failed, appended to `errors`.
void finish_links(std::span<const std::unique_ptr<FieldLink>> links, bool blank,
                  std::chrono::milliseconds wait, std::vector<std::string>& errors);
// Every link's counters (`per_link`, zero where a channel has none) and their sum (latencies:
// the worst link's).
LinkStats link_totals(std::span<const std::unique_ptr<FieldLink>> links,
                      std::vector<LinkStats>& per_link);

// Runs the loop; `stop` (set from a signal handler) ends it after the current frame. Throws what
// resolve_conditions throws for a timeline setting no atmosphere gives, and what `on_frame` throws.
LoopSummary run_frames(const HybridHost& host, const Scene& scene, const ThresholdModel& threshold,
                       const ConditionInputs& base, const Trajectory& trajectory,
                       const ConditionTimeline& timeline,
                       std::span<const std::unique_ptr<FieldLink>> links,
                       const FrameLoopOptions& options, const std::atomic<bool>& stop,
                       const std::function<void(const LoopFrame&)>& on_frame = {});

// `caligo send`: `frames` fields from a fixed eye, paced by the projector's field clock, on the
// link of channel `channel` alone; the summary, and the points of each list sent (the last).
struct SendSummary {
  LoopSummary loop;
  std::size_t points_per_list = 0;
};
SendSummary send_from_fixed_eye(const HybridHost& host, const Scene& scene,
                                const ThresholdModel& threshold, const ConditionInputs& base,
                                const EyePoint& eye, std::unique_ptr<FieldLink>& link,
                                std::size_t channel, long long frames);

}  // namespace caligo::host
