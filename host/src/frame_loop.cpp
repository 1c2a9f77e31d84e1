#include "caligo/host/frame_loop.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <thread>

namespace caligo::host {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

ConditionInputs inputs_at(const ConditionInputs& base, const ConditionTimeline& timeline,
                          double t) {
  ConditionInputs in = base;
  if (const auto r = timeline.rvr_m(t)) in.rvr = Metres(*r);
  if (const auto b = timeline.background_cd_m2(t)) in.background = CandelaPerM2(*b);
  if (const auto s = timeline.light_step(t)) in.light_steps.all = *s;
  if (base.time) in.time = UtcTime{base.time->unix_seconds + std::floor(t)};
  return in;
}

bool same_settings(const ConditionInputs& a, const ConditionInputs& b) {
  return a.rvr.value() == b.rvr.value() && a.mor == b.mor && a.background == b.background &&
         a.light_steps == b.light_steps && a.time == b.time;
}

void FrameLoopOptions::validate() const {
  if (!(rate_hz > 0.0 && rate_hz <= 1000.0)) {
    throw std::invalid_argument("frame loop: rate must lie in (0, 1000] Hz");
  }
  if (frames < 1) throw std::invalid_argument("frame loop: frames must be at least 1");
}

double send_fields(std::span<const std::unique_ptr<FieldLink>> links, const HostFrame& frame,
                   std::chrono::milliseconds wait) {
  const auto t0 = Clock::now();
  for (std::size_t c = 0; c < links.size() && c < frame.channels.size(); ++c) {
    FieldLink* link = links[c].get();
    if (link == nullptr) continue;
    // The others heard first (what they sent read, heartbeats due sent): waiting up to `wait` on
    // each projector in turn would otherwise leave one unheard for two waits — past its
    // watchdog's 100 ms when two lists are late, which blanks it, so that its own list is late
    // next time, and so on (seen in CI under load: a run at 6.7 frames/s until it ended).
    for (const auto& other : links) {
      if (other && other.get() != link && !other->failure())
        other->poll(std::chrono::milliseconds(0));
    }
    if (link->newest() != 0) link->wait_drawn(link->newest(), std::max(wait, link->drawn_within()));
    link->commit(frame.channels[c].display_list);
    link->poll(std::chrono::milliseconds(0));
  }
  return seconds_since(t0);
}

void finish_links(std::span<const std::unique_ptr<FieldLink>> links, bool blank,
                  std::chrono::milliseconds wait, std::vector<std::string>& errors) {
  for (const auto& l : links) {
    if (!l) continue;
    if (l->failure()) {  // its lists since are counted lost; the others ran on
      errors.push_back(l->name() + ": link failed: " + *l->failure());
      continue;
    }
    try {
      if (blank) {
        l->set_parameter(protocol::Parameter::blank, 1);
      } else {
        l->finish(wait);
      }
    } catch (const std::exception& e) {
      errors.push_back(e.what());
    }
  }
}

LinkStats link_totals(std::span<const std::unique_ptr<FieldLink>> links,
                      std::vector<LinkStats>& per_link) {
  LinkStats t;
  per_link.assign(links.size(), LinkStats{});
  for (std::size_t c = 0; c < links.size(); ++c) {
    if (!links[c]) continue;
    const LinkStats s = links[c]->stats();
    per_link[c] = s;
    t.committed += s.committed, t.acked += s.acked, t.drawn += s.drawn, t.lost += s.lost;
    t.retransmits += s.retransmits, t.refused += s.refused;
    t.heartbeats += s.heartbeats, t.status_requests += s.status_requests;
    t.latency_p50_s = std::max(t.latency_p50_s, s.latency_p50_s);
    t.latency_p99_s = std::max(t.latency_p99_s, s.latency_p99_s);
    t.latency_max_s = std::max(t.latency_max_s, s.latency_max_s);
  }
  return t;
}

LoopSummary run_frames(const HybridHost& host, const Scene& scene, const ThresholdModel& threshold,
                       const ConditionInputs& base, const Trajectory& trajectory,
                       const ConditionTimeline& timeline,
                       std::span<const std::unique_ptr<FieldLink>> links,
                       const FrameLoopOptions& options, const std::atomic<bool>& stop,
                       const std::function<void(const LoopFrame&)>& on_frame) {
  options.validate();
  LoopSummary out;
  const auto period = std::chrono::duration<double>(1.0 / options.rate_hz);
  std::optional<ConditionInputs> in;
  Conditions conditions;
  std::optional<HostFrame> previous, spare;  // spare: the frame before last, its buffers reused
  std::vector<double> schedule_s, background_s, field_s, raster_s, send_s, frame_s;
  const auto start = Clock::now();
  for (long long k = 0; k < options.frames; ++k) {
    if (stop) {
      out.interrupted = true;
      break;
    }
    const auto frame_start = Clock::now();
    const double t = static_cast<double>(k) / options.rate_hz;
    ConditionInputs now = inputs_at(base, timeline, t);
    if (!in || !same_settings(now, *in)) {
      conditions = resolve_conditions(scene, threshold, now);
      in = std::move(now);
    }
    LoopFrame lf;
    lf.number = k;
    lf.t_s = t;
    lf.eye = trajectory.at(t);
    HostFrame f =
        host.frame(conditions, lf.eye, static_cast<std::uint64_t>(k),
                   previous ? &*previous : nullptr, options.video, spare ? &*spare : nullptr);
    lf.send_s = send_fields(links, f, options.field_wait);
    lf.inputs = &*in;
    lf.conditions = &conditions;
    lf.frame = &f;
    if (on_frame) on_frame(lf);
    schedule_s.push_back(f.stage_s.schedule);
    background_s.push_back(f.stage_s.background);
    field_s.push_back(f.stage_s.field);
    raster_s.push_back(f.stage_s.surfaces + f.stage_s.lights + f.stage_s.video);
    send_s.push_back(lf.send_s);
    frame_s.push_back(seconds_since(frame_start));
    spare = std::move(previous);
    previous = std::move(f);
    out.frames = k + 1;
    if (options.realtime) {
      std::this_thread::sleep_until(
          start + std::chrono::duration_cast<Clock::duration>(period * static_cast<double>(k + 1)));
    }
  }
  // Interrupted: the beams go dark. Otherwise the last lists are seen drawn.
  finish_links(links, out.interrupted, options.finish_wait, out.link_errors);
  out.total = link_totals(links, out.links);
  out.stage_s = {median(schedule_s), median(background_s), median(field_s),
                 median(raster_s),   median(send_s),       median(frame_s)};
  out.elapsed_s = seconds_since(start);
  return out;
}

SendSummary send_from_fixed_eye(const HybridHost& host, const Scene& scene,
                                const ThresholdModel& threshold, const ConditionInputs& base,
                                const EyePoint& eye, std::unique_ptr<FieldLink>& link,
                                std::size_t channel, long long frames) {
  std::vector<std::unique_ptr<FieldLink>> links(host.channels().size());
  links.at(channel) = std::move(link);
  FrameLoopOptions options;
  options.frames = frames;
  const std::atomic<bool> never{false};
  SendSummary s;
  try {
    s.loop = run_frames(host, scene, threshold, base, Trajectory::fixed(eye), {}, links, options,
                        never, [&](const LoopFrame& f) {
                          s.points_per_list = f.frame->channels[channel].display_list.size();
                        });
  } catch (...) {
    link = std::move(links[channel]);
    throw;
  }
  link = std::move(links[channel]);
  return s;
}

}  // namespace caligo::host
