#include "caligo/host/image_generator.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <thread>

#include "caligo/core/time.hpp"
#include "caligo/protocol/pcap.hpp"

namespace caligo::host {
namespace cigi = protocol::cigi;
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const auto k = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size()))) - 1;
  return v[std::min(k, v.size() - 1)];
}

// How fast the host clock's offset may grow between the least delays it is read at: ten times a
// crystal's drift (±100 ppm), so a host clock slower than the IG's is followed, and a frame
// early by 5 ms ages out of the offset in 5 s.
constexpr double kOffsetLeak = 1e-3;
// A timestamp this far before the last one is a restarted host clock, read afresh (a datagram
// only reordered on the network is a frame or two older; one late by seconds is newer).
constexpr double kClockRestart_s = 1.0;

std::string metres(double m) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f m", m);
  return buf;
}

}  // namespace

IgSession::IgSession(const Scene& scene, const ThresholdModel& threshold, ConditionInputs base,
                     IgSessionOptions options)
    : scene_(scene),
      threshold_(threshold),
      base_(std::move(base)),
      inputs_(base_),
      options_(options),
      frame_(scene.origin) {}

bool IgSession::operating() const {
  return mode_ == cigi::IgMode::operate || mode_ == cigi::IgMode::debug;
}

void IgSession::reset() {
  inputs_ = base_;
  ownship_.reset();
  ownship_rates_.reset();
  host_clock_ = {};
  view_ = {};
  global_visibility_m_.reset();
  ground_fog_.reset();
  calligraphic_ = true;
}

void IgSession::say(std::string text) {
  // A few per frame at most: a host that repeats a bad packet every frame gets its message once
  // a frame, not a flood.
  if (messages_.size() < 8) messages_.push_back(std::move(text));
}

std::vector<std::string> IgSession::take_messages() {
  std::vector<std::string> out;
  out.swap(messages_);
  return out;
}

double IgSession::HostClock::leaked_offset_s(double now_s) const {
  return offset_s + kOffsetLeak * std::max(0.0, now_s - offset_at_s);
}

double IgSession::host_time_s(double now_s) const {
  return host_clock_.running ? now_s - host_clock_.leaked_offset_s(now_s) : now_s;
}

void IgSession::read_timestamp(const cigi::IgControl& c) {
  HostClock& h = host_clock_;
  // The host starts or stops sending timestamps: the ownship's time is on the other clock, so
  // it stays where that clock has moved it, and its rates run on from this message.
  std::optional<Ownship> rebased;
  if (h.running != c.timestamp_valid && ownship_) {
    rebased = moved(*ownship_, host_time_s(now_s_));
  }
  if (!c.timestamp_valid) {
    h.running = false;  // the message's time stays its arrival
  } else if (!h.running) {
    h.running = true;
    h.host_s = static_cast<double>(c.timestamp_10us) * 1e-5;
    h.offset_s = now_s_ - h.host_s;
  } else {
    // The step from the last timestamp, modulo 2^32 (the counter wraps every 11.9 hours).
    const double step_s =
        static_cast<double>(static_cast<std::int32_t>(c.timestamp_10us - h.last_10us)) * 1e-5;
    h.host_s += step_s;
    const double delay_s = now_s_ - h.host_s;
    const double leaked_s = h.leaked_offset_s(now_s_);
    // The least delay: a datagram late on the network leaves the offset as it was, so the host
    // time read at any IG time only ever grows and the eye only moves on by its rates.
    h.offset_s = step_s < -kClockRestart_s ? delay_s : std::min(leaked_s, delay_s);
  }
  if (h.running) {
    h.offset_at_s = now_s_;
    h.last_10us = c.timestamp_10us;
    message_s_ = h.host_s;
  }
  if (rebased) {
    ownship_ = *rebased;
    ownship_->at_s = message_s_;
  }
}

void IgSession::apply(const cigi::DecodedMessage& message, double now_s) {
  now_s_ = now_s;
  message_s_ = now_s;
  for (const cigi::Packet& p : message.packets) apply(p);
  update_visibility();
}

// Each packet the session reads changes its state and is counted applied, or is counted ignored
// (with a message where the host sent something wrong); Component Control counts itself.
void IgSession::apply(const cigi::Packet& packet) {
  const Taken t = std::visit([this](const auto& p) { return take(p); }, packet);
  if (t == Taken::applied) ++applied_;
  if (t == Taken::ignored) ++ignored_;
}

IgSession::Taken IgSession::take(const cigi::IgControl& c) {
  const bool was_running = mode_ != cigi::IgMode::reset_standby;
  mode_ = c.ig_mode;
  if (mode_ == cigi::IgMode::reset_standby && was_running) reset();
  host_frame_ = c.host_frame;
  if (mode_ != cigi::IgMode::reset_standby) read_timestamp(c);
  if (c.database_number > 0) database_ = c.database_number;  // the scene is always loaded
  return Taken::applied;
}

IgSession::Taken IgSession::take(const cigi::EntityControl& e) {
  if (e.entity_id != 0) return Taken::ignored;  // caligo draws no other entities
  if (e.attach_state) {
    say("caligo: the ownship (entity 0) cannot be attached to another entity; ignored");
    return Taken::ignored;
  }
  if (!(std::fabs(e.lat_deg) <= 90.0) || !(std::fabs(e.lon_deg) <= 180.0) ||
      !(std::fabs(e.alt_m) <= 1e6) || !std::isfinite(e.yaw_deg) || !std::isfinite(e.pitch_deg) ||
      !std::isfinite(e.roll_deg)) {
    say("caligo: the ownship's position or attitude is off the Earth or not a number; "
        "ignored");
    return Taken::ignored;
  }
  if (e.entity_state == 2) {
    ownship_.reset();
    ownship_rates_.reset();
  } else {
    ownship_ =
        Ownship{{e.lat_deg, e.lon_deg, e.alt_m}, {e.yaw_deg, e.pitch_deg, e.roll_deg}, message_s_};
  }
  return Taken::applied;
}

IgSession::Taken IgSession::take(const cigi::ViewControl& v) {
  if (v.entity_id != 0) return Taken::ignored;
  for (const float x : {v.x_m, v.y_m, v.z_m, v.roll_deg, v.pitch_deg, v.yaw_deg}) {
    if (!std::isfinite(x) || std::fabs(x) > 1e4f) {
      say("caligo: a View Control offset is not a finite number of metres or degrees; "
          "ignored");
      return Taken::ignored;
    }
  }
  // Only the fields the host enables change (ICD: each enable flag).
  if (v.x_enable) view_.x_m = v.x_m;
  if (v.y_enable) view_.y_m = v.y_m;
  if (v.z_enable) view_.z_m = v.z_m;
  if (v.roll_enable) view_.rotation.roll_deg = v.roll_deg;
  if (v.pitch_enable) view_.rotation.pitch_deg = v.pitch_deg;
  if (v.yaw_enable) view_.rotation.yaw_deg = v.yaw_deg;
  return Taken::applied;
}

IgSession::Taken IgSession::take(const cigi::CelestialSphereControl& s) {
  if (!s.ephemeris_enable) {
    inputs_.time = base_.time;  // no ephemeris: the background stays as set
  } else if (s.date_time_valid) {
    const unsigned month = s.date_mmddyyyy / 1000000U;
    const unsigned day = s.date_mmddyyyy / 10000U % 100U;
    const unsigned year = s.date_mmddyyyy % 10000U;
    char iso[40];
    std::snprintf(iso, sizeof iso, "%04u-%02u-%02uT%02u:%02u:00Z", year, month, day,
                  static_cast<unsigned>(s.hour), static_cast<unsigned>(s.minute));
    try {
      inputs_.time = parse_iso8601(iso);
    } catch (const std::exception&) {
      say("caligo: Celestial Sphere Control date " + std::to_string(s.date_mmddyyyy) +
          " is not a date MMDDYYYY; ignored");
      return Taken::ignored;
    }
  }
  return Taken::applied;
}

IgSession::Taken IgSession::take(const cigi::AtmosphereControl& a) {
  if (!std::isfinite(a.visibility_m) || !(a.visibility_m > 0.0f)) {
    say("caligo: Atmosphere Control visibility " + metres(a.visibility_m) +
        " is not a positive range; ignored");
    return Taken::ignored;
  }
  global_visibility_m_ = a.visibility_m;
  return Taken::applied;
}

IgSession::Taken IgSession::take(const cigi::WeatherControl& w) {
  if (w.layer_id != 0 || w.scope != 0) {
    return Taken::ignored;  // clouds, precipitation and regional weather: not modelled
  }
  if (!w.weather_enable) {
    ground_fog_.reset();
  } else if (std::isfinite(w.visibility_m) && w.visibility_m > 0.0f &&
             std::isfinite(w.base_elevation_m) && std::isfinite(w.thickness_m) &&
             w.thickness_m >= 0.0f) {
    ground_fog_ = w;
  } else {
    say("caligo: Weather Control ground fog needs a positive visibility and thickness; ignored");
    return Taken::ignored;
  }
  return Taken::applied;
}

IgSession::Taken IgSession::take(const cigi::ComponentControl& c) {
  component(c.component_class, c.component_id, c.instance_id, c.component_state);
  return Taken::counted;
}

IgSession::Taken IgSession::take(const cigi::ShortComponentControl& c) {
  component(c.component_class, c.component_id, c.instance_id, c.component_state);
  return Taken::counted;
}

IgSession::Taken IgSession::take(const cigi::RateControl& r) {
  if (r.entity_id != 0 || r.apply_to_articulated_part) return Taken::ignored;
  for (const float x : {r.x_m_s, r.y_m_s, r.z_m_s, r.roll_deg_s, r.pitch_deg_s, r.yaw_deg_s}) {
    if (!std::isfinite(x) || std::fabs(x) > 1e4f) {
      say("caligo: a Rate Control rate is not a finite number; ignored");
      return Taken::ignored;
    }
  }
  // The new rates run from where the old ones have taken the ownship by now (ICD: rates hold
  // until new rates are sent).
  if (ownship_) ownship_ = moved(*ownship_, message_s_);
  ownship_rates_ = r;
  return Taken::applied;
}

void IgSession::component(std::uint8_t cls, std::uint16_t id, std::uint16_t instance,
                          std::uint8_t state) {
  if (cls != kSystemComponentClass || (id != kLightStepComponent && id != kCalligraphicComponent)) {
    ++ignored_;
    return;
  }
  if (id == kCalligraphicComponent) {
    if (state > 1) {
      say("caligo: calligraphic component state " + std::to_string(state) +
          " is neither 0 (off) nor 1 (on); ignored");
      ++ignored_;
      return;
    }
    calligraphic_ = state == 1;
    ++applied_;
    return;
  }
  if (state < 1 || state > 5) {
    say("caligo: light step " + std::to_string(state) + " is not a step 1..5; ignored");
    ++ignored_;
    return;
  }
  if (instance == kAllCircuits) {
    inputs_.light_steps = CircuitSteps{};
    inputs_.light_steps.all = state;
  } else if (instance < scene_.step_groups.size() ||
             (scene_.step_groups.empty() && instance < CircuitSteps::kCircuits)) {
    inputs_.light_steps.own[instance] = static_cast<std::int8_t>(state);
  } else {
    say("caligo: light-step circuit " + std::to_string(instance) +
        " is not one of the scene's; ignored");
    ++ignored_;
    return;
  }
  ++applied_;
}

void IgSession::update_visibility() {
  std::optional<double> v = global_visibility_m_;
  if (ground_fog_) {
    // The fog layer sets the visibility where the RVR is measured: on the runway. caligo's
    // atmosphere is homogeneous, so the layer's bounds only say whether the runway is in it.
    double runway_msl = scene_.origin.elevation.value();
    if (!scene_.runway_ends.empty()) {
      runway_msl +=
          scene_.runway_ends[find_runway_end(scene_, base_.runway).value_or(0)].elevation_m;
    }
    const double base = ground_fog_->base_elevation_m;
    if (runway_msl >= base && runway_msl <= base + ground_fog_->thickness_m) {
      v = ground_fog_->visibility_m;
    }
  }
  if (!v) {
    inputs_.rvr = base_.rvr;
    inputs_.mor = base_.mor;
  } else if (options_.visibility_is == VisibilityMeaning::rvr) {
    inputs_.rvr = Metres(*v);
    inputs_.mor.reset();
  } else {
    inputs_.mor = Metres(*v);
  }
}

const Conditions& IgSession::conditions() {
  if (!resolved_for_ || !same_settings(*resolved_for_, inputs_)) {
    try {
      conditions_ = resolve_conditions(scene_, threshold_, inputs_);
      resolved_for_ = inputs_;
    } catch (const std::exception& e) {
      say(std::string("caligo: ") + e.what() + "; the conditions before it stay");
      if (!resolved_for_) {  // nothing before it: the command line's
        conditions_ = resolve_conditions(scene_, threshold_, base_);
        resolved_for_ = base_;
      }
      inputs_ = *resolved_for_;
    }
  }
  return conditions_;
}

IgSession::Ownship IgSession::moved(const Ownship& o, double t_s) const {
  const double dt = ownship_rates_ ? std::max(0.0, t_s - o.at_s) : 0.0;
  if (dt == 0.0) return o;
  const cigi::RateControl& r = *ownship_rates_;
  Ownship out = o;
  out.at_s = t_s;
  // Angular rates as rates of yaw, pitch and roll (exact for the World/Parent system; for Local
  // body rates, to first order in the attitude change).
  out.attitude.yaw_deg += r.yaw_deg_s * dt;
  out.attitude.pitch_deg = std::clamp(o.attitude.pitch_deg + r.pitch_deg_s * dt, -90.0, 90.0);
  out.attitude.roll_deg += r.roll_deg_s * dt;
  // Linear: the displacement as an offset from the entity's last position, in the body axes
  // (Local) or in the local level frame (World/Parent: x north, y east, z down, which is the
  // body frame of a level attitude heading north).
  geodesy::BodyOffset move;
  move.x_m = r.x_m_s * dt, move.y_m = r.y_m_s * dt, move.z_m = r.z_m_s * dt;
  const EyePoint p = frame_.eye(o.at, r.coordinate_system ? o.attitude : geodesy::Attitude{}, move);
  out.at = frame_.to_geodetic(p.east_m, p.north_m, p.up_m);
  return out;
}

EyePoint IgSession::eye(std::optional<double> now_s) const {
  if (!ownship_) return {};
  const Ownship o = now_s ? moved(*ownship_, host_time_s(*now_s)) : *ownship_;
  return frame_.eye(o.at, o.attitude, view_);
}

void IgLoopOptions::validate() const {
  if (!(free_rate_hz > 0.0 && free_rate_hz <= 1000.0)) {
    throw std::invalid_argument("IG: the free-running rate must lie in (0, 1000] Hz");
  }
  if (host_frames < 0) throw std::invalid_argument("IG: host frames must not be negative");
}

IgSummary run_image_generator(const HybridHost& hybrid, const HybridHost* raster_only,
                              IgSession& session, std::span<const std::unique_ptr<FieldLink>> links,
                              const IgLoopOptions& options, const std::atomic<bool>& stop,
                              const std::function<void(const IgFrame&)>& on_frame) {
  options.validate();
  protocol::UdpSocket socket(options.listen.address, options.listen.port);
  if (options.on_listening) options.on_listening(socket.local());
  std::optional<protocol::PcapWriter> capture;
  if (options.capture) capture.emplace(*options.capture);
  IgSummary out;
  std::vector<std::uint8_t> buf(cigi::kMaxDatagram);
  std::vector<std::uint8_t> reply;
  cigi::DecodedMessage message;
  std::vector<double> sof_latency;
  std::optional<protocol::UdpEndpoint> host;
  cigi::ByteOrder host_order = cigi::ByteOrder::big;
  std::uint32_t ig_frame = 0;
  std::optional<HostFrame> previous, spare;
  bool blanked = false;
  const auto start = Clock::now();
  const auto wall = [&] {
    return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch())
        .count();
  };

  // Start of Frame (and the session's messages) to the host, in the host's byte order.
  const auto send_start_of_frame = [&](Clock::time_point arrived) {
    if (!host) return;
    cigi::StartOfFrame sof;
    sof.database_number = session.database();
    sof.ig_mode = session.operating() ? cigi::IgMode::operate : cigi::IgMode::reset_standby;
    sof.timestamp_valid = true;
    sof.timestamp_10us = static_cast<std::uint32_t>(
        std::chrono::duration_cast<std::chrono::microseconds>(Clock::now() - start).count() / 10);
    sof.ig_frame = ig_frame;
    sof.last_host_frame = session.host_frame();
    reply.clear();
    cigi::append(reply, sof, host_order);
    for (const std::string& text : session.take_messages()) {
      cigi::IgMessage m;
      m.message_id = static_cast<std::uint16_t>(out.messages.size());
      m.set(text);
      if (reply.size() + cigi::size_of(m) > 1400) break;  // one datagram, no fragments
      cigi::append(reply, m, host_order);
      out.messages.push_back(text);
    }
    try {
      socket.send_to(*host, reply);
    } catch (const std::runtime_error&) {
      return;  // the host is not listening (yet): UDP loses it, as the network would
    }
    if (capture) capture->write(wall(), socket.local(), *host, reply);
    sof_latency.push_back(std::chrono::duration<double>(Clock::now() - arrived).count());
    ++out.sof_sent;
  };

  // One datagram from the network: decoded and applied, or counted bad.
  const auto take = [&](const protocol::UdpSocket::Received& r) -> bool {
    const std::span<const std::uint8_t> d(buf.data(), r.size);
    if (capture) capture->write(wall(), r.from, socket.local(), d);
    if (r.truncated) {
      ++out.cigi_bad;
      ++out.bad_reasons["longer than the largest datagram"];
      return false;
    }
    const cigi::DecodeResult res = cigi::decode(d, message);
    if (!res.ok) {
      ++out.cigi_bad;
      ++out.bad_reasons[std::string(cigi::to_string(res.error))];
      return false;
    }
    if (!std::holds_alternative<cigi::IgControl>(message.packets.front())) {
      ++out.cigi_bad;  // a Start of Frame sent to the IG: not a host message
      ++out.bad_reasons["an IG-to-host message sent to the IG"];
      return false;
    }
    session.apply(message, seconds_since(start));
    out.cigi_packets += message.packets.size();
    out.cigi_skipped += static_cast<std::uint64_t>(message.skipped);
    host = protocol::UdpEndpoint{r.from.address,
                                 options.host_port != 0 ? options.host_port : r.from.port};
    host_order = message.order;
    ++out.host_frames;
    return true;
  };

  // Between frames drawn (Standby, a quiet host): each link's heartbeat and acknowledgements,
  // so the projector's watchdog does not blank what the IG has not blanked itself.
  const auto keep_links = [&] {
    for (const auto& l : links) {
      if (l && !l->failure()) l->poll(std::chrono::milliseconds(0));
    }
  };

  // One IG frame with the session's state.
  const auto draw = [&]() {
    if (!session.operating() || !session.ready()) {
      keep_links();
      if (!session.operating() && !blanked && ig_frame > 0) {
        finish_links(links, true, options.finish_wait, out.link_errors);
        blanked = true;
      }
      return;
    }
    if (blanked) {
      for (const auto& l : links) {
        if (!l || l->failure()) continue;
        try {
          l->set_parameter(protocol::Parameter::blank, 0);
        } catch (const std::exception& e) {
          out.link_errors.push_back(l->name() + ": unblank: " + e.what());
        }
      }
      blanked = false;
    }
    const bool use_calligraphic = session.calligraphic() || raster_only == nullptr;
    const HybridHost& h = use_calligraphic ? hybrid : *raster_only;
    IgFrame f;
    f.loop.number = out.ig_frames;
    f.loop.t_s = seconds_since(start);
    // Free-running frames move the ownship on by its rates to the frame's time; a host-synced
    // frame draws the host's frame as sent (and so the same bits for the same stream).
    f.loop.eye = options.sync == SyncMode::free ? session.eye(seconds_since(start)) : session.eye();
    const Conditions& conditions = session.conditions();
    HostFrame frame = h.frame(conditions, f.loop.eye, ig_frame, previous ? &*previous : nullptr,
                              options.video, spare ? &*spare : nullptr);
    f.loop.send_s = send_fields(links, frame, options.field_wait);
    f.loop.inputs = &session.inputs();
    f.loop.conditions = &conditions;
    f.loop.frame = &frame;
    f.host_frame = session.host_frame();
    f.ig_frame = ig_frame;
    f.cigi_packets = out.cigi_packets;
    f.cigi_bad = out.cigi_bad;
    f.calligraphic = use_calligraphic;
    ++out.ig_frames;
    if (on_frame) on_frame(f);
    spare = std::move(previous);
    previous = std::move(frame);
  };

  const auto done = [&] {
    return options.host_frames > 0 && out.host_frames >= options.host_frames;
  };
  if (options.sync == SyncMode::host) {
    // Each IG Control starts an IG frame: its Start of Frame at once, then the frame — unless a
    // newer datagram was already waiting when this one was read (the IG fell behind its host):
    // then only the newest is drawn, so the lag stays one frame, and every host frame still gets
    // its Start of Frame. (A datagram that comes after the Start of Frame is the host answering
    // it, as a host in synchronous operation does.)
    while (!done()) {
      if (stop) {
        out.interrupted = true;
        break;
      }
      const auto r = socket.receive(buf, std::chrono::milliseconds(20));
      if (!r) {
        keep_links();  // the host is quiet: the projectors still hear from us
        continue;
      }
      const auto arrived = Clock::now();
      if (!take(*r)) continue;
      const bool behind = socket.readable() && !done();
      ++ig_frame;
      send_start_of_frame(arrived);
      if (behind) {
        ++out.frames_skipped;
        continue;
      }
      draw();
    }
  } else {
    const auto period = std::chrono::duration<double>(1.0 / options.free_rate_hz);
    auto next = Clock::now();
    while (!done()) {
      if (stop) {
        out.interrupted = true;
        break;
      }
      next += std::chrono::duration_cast<Clock::duration>(period);
      // Until the tick: every datagram that arrives, applied in order.
      while (!done()) {
        const auto left = next - Clock::now();
        if (left <= Clock::duration::zero()) break;
        const auto r =
            socket.receive(buf, std::chrono::duration_cast<std::chrono::microseconds>(left));
        if (r) take(*r);
      }
      ++ig_frame;
      send_start_of_frame(Clock::now());
      draw();
      if (Clock::now() > next + std::chrono::duration_cast<Clock::duration>(period)) {
        next = Clock::now();  // a frame longer than the period: the clock starts again
      }
    }
  }
  if (!blanked) finish_links(links, out.interrupted, options.finish_wait, out.link_errors);
  out.total = link_totals(links, out.links);
  out.cigi_ignored = session.ignored();
  out.sof_latency_p50_s = quantile(sof_latency, 0.5);
  out.sof_latency_p99_s = quantile(sof_latency, 0.99);
  out.sof_latency_max_s = quantile(sof_latency, 1.0);
  out.elapsed_s = seconds_since(start);
  return out;
}

}  // namespace caligo::host
