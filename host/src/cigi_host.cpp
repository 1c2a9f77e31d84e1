#include "caligo/host/cigi_host.hpp"

#include <cmath>
#include <ctime>
#include <set>
#include <stdexcept>
#include <thread>

#include "caligo/host/image_generator.hpp"

namespace caligo::host {
namespace cigi = protocol::cigi;
namespace {

using Clock = std::chrono::steady_clock;

// The UTC date and time of `t` as Celestial Sphere Control carries it (to the minute).
void set_date(cigi::CelestialSphereControl& c, UtcTime t) {
  const auto s = static_cast<std::time_t>(std::floor(t.unix_seconds));
  std::tm tm{};
  gmtime_r(&s, &tm);
  c.hour = static_cast<std::uint8_t>(tm.tm_hour);
  c.minute = static_cast<std::uint8_t>(tm.tm_min);
  c.date_mmddyyyy = static_cast<std::uint32_t>((tm.tm_mon + 1) * 1000000 + tm.tm_mday * 10000 +
                                               (tm.tm_year + 1900));
}

}  // namespace

void CigiHostScript::validate() const {
  if (!(rate_hz > 0.0 && rate_hz <= 1000.0)) {
    throw std::invalid_argument("CIGI host: the rate must lie in (0, 1000] Hz");
  }
  if (!(visibility_m > 0.0) || !std::isfinite(visibility_m)) {
    throw std::invalid_argument("CIGI host: the visibility must be a positive range");
  }
  if (light_step && (*light_step < 1 || *light_step > 5)) {
    throw std::invalid_argument("CIGI host: the light step must be 1..5");
  }
}

std::vector<std::uint8_t> host_datagram(const CigiHostScript& script,
                                        const geodesy::SceneFrame& frame,
                                        const Trajectory& trajectory, long long k,
                                        std::uint32_t last_ig_frame, HostFrameSent* sent) {
  HostFrameSent s;
  s.host_frame = static_cast<std::uint32_t>(k + 1);
  s.t_s = static_cast<double>(k) / script.rate_hz;
  s.eye = trajectory.at(s.t_s);
  s.ownship = frame.to_geodetic(s.eye.east_m, s.eye.north_m, s.eye.up_m);
  s.attitude = frame.local_attitude(s.ownship, s.eye);
  std::vector<std::uint8_t> d;
  cigi::IgControl ig;
  ig.ig_mode = cigi::IgMode::operate;
  ig.host_frame = s.host_frame;
  ig.timestamp_valid = true;
  ig.timestamp_10us = static_cast<std::uint32_t>(std::llround(s.t_s * 1e5));
  ig.last_ig_frame = last_ig_frame;
  cigi::append(d, ig, script.order);
  cigi::EntityControl e;
  e.entity_id = 0;
  e.entity_state = 1;
  e.lat_deg = s.ownship.lat_deg;
  e.lon_deg = s.ownship.lon_deg;
  e.alt_m = s.ownship.height_m;
  e.yaw_deg = static_cast<float>(s.attitude.yaw_deg);
  e.pitch_deg = static_cast<float>(s.attitude.pitch_deg);
  e.roll_deg = static_cast<float>(s.attitude.roll_deg);
  cigi::append(d, e, script.order);
  // The ownship's velocity over the next frame, in its local level frame (north, east, down):
  // an IG running on its own clock moves it on between host frames.
  {
    const double dt = 1.0 / script.rate_hz;
    const EyePoint next = trajectory.at(s.t_s + dt);
    const geodesy::SceneFrame here(
        Observer{s.ownship.lat_deg, s.ownship.lon_deg, Metres(s.ownship.height_m)});
    const auto enu = here.to_scene(frame.to_geodetic(next.east_m, next.north_m, next.up_m));
    cigi::RateControl r;
    r.entity_id = 0;
    r.x_m_s = static_cast<float>(enu[1] / dt);
    r.y_m_s = static_cast<float>(enu[0] / dt);
    r.z_m_s = static_cast<float>(-enu[2] / dt);
    cigi::append(d, r, script.order);
  }
  const long long every = std::max(1LL, std::llround(script.rate_hz));
  if (k % every == 0) {
    cigi::ViewControl v;
    v.entity_id = 0;
    v.x_enable = v.y_enable = v.z_enable = v.roll_enable = v.pitch_enable = v.yaw_enable = true;
    cigi::append(d, v, script.order);
    cigi::CelestialSphereControl c;
    c.date_time_valid = script.time.has_value();
    if (script.time) set_date(c, UtcTime{script.time->unix_seconds + std::floor(s.t_s)});
    cigi::append(d, c, script.order);
    cigi::AtmosphereControl a;
    a.atmospheric_model_enable = true;
    a.visibility_m = static_cast<float>(script.visibility_m);
    cigi::append(d, a, script.order);
    if (script.light_step) {
      cigi::ShortComponentControl sc;
      sc.component_class = kSystemComponentClass;
      sc.component_id = kLightStepComponent;
      sc.instance_id = kAllCircuits;
      sc.component_state = static_cast<std::uint8_t>(*script.light_step);
      cigi::append(d, sc, script.order);
    }
  }
  if (sent) *sent = s;
  return d;
}

CigiHostSummary run_cigi_host(const CigiHostScript& script, const geodesy::SceneFrame& frame,
                              const Trajectory& trajectory, const CigiHostOptions& options,
                              const std::atomic<bool>& stop,
                              const std::function<void(const HostFrameSent&)>& on_frame) {
  script.validate();
  if (options.to.empty()) throw std::invalid_argument("CIGI host: no IG to send to");
  long long frames = options.frames;
  if (frames <= 0) {
    frames = static_cast<long long>(std::floor(trajectory.duration_s() * script.rate_hz)) + 1;
  }
  protocol::UdpSocket socket(options.listen.address, options.listen.port);
  CigiHostSummary out;
  std::vector<std::uint8_t> buf(cigi::kMaxDatagram);
  cigi::DecodedMessage message;
  std::uint32_t last_ig_frame = 0;
  std::set<std::uint32_t> acknowledged;
  // Reads every Start of Frame that has come, waiting up to `wait` for the first; returns
  // whether one named `host_frame`.
  const auto listen = [&](std::chrono::microseconds wait, std::uint32_t host_frame) {
    bool named = false;
    for (;;) {
      const auto r = socket.receive(buf, wait);
      if (!r) return named;
      wait = std::chrono::microseconds(0);
      if (!cigi::decode(std::span<const std::uint8_t>(buf.data(), r->size), message).ok ||
          !std::holds_alternative<cigi::StartOfFrame>(message.packets.front())) {
        ++out.bad_datagrams;
        continue;
      }
      const auto& sof = std::get<cigi::StartOfFrame>(message.packets.front());
      ++out.sof_received;
      last_ig_frame = sof.ig_frame;
      acknowledged.insert(sof.last_host_frame);
      named = named || sof.last_host_frame == host_frame;
      for (const cigi::Packet& p : message.packets) {
        if (const auto* m = std::get_if<cigi::IgMessage>(&p)) {
          out.ig_messages.emplace_back(m->view());
        }
      }
      if (named && options.pace == HostPace::start_of_frame) return true;
    }
  };
  const auto start = Clock::now();
  const auto period = std::chrono::duration<double>(1.0 / script.rate_hz);
  for (long long k = 0; k < frames; ++k) {
    if (stop) {
      out.interrupted = true;
      break;
    }
    HostFrameSent sent;
    const std::vector<std::uint8_t> d =
        host_datagram(script, frame, trajectory, k, last_ig_frame, &sent);
    for (const protocol::UdpEndpoint& to : options.to) socket.send_to(to, d);
    ++out.frames_sent;
    if (on_frame) on_frame(sent);
    if (options.pace == HostPace::start_of_frame) {
      // Each IG answers; wait for as many answers as there are IGs (at most 100 ms in all).
      const auto deadline = Clock::now() + std::chrono::milliseconds(100);
      std::size_t answers = 0;
      while (answers < options.to.size() && Clock::now() < deadline) {
        const auto left =
            std::chrono::duration_cast<std::chrono::microseconds>(deadline - Clock::now());
        if (listen(left, sent.host_frame)) ++answers;
      }
    } else {
      const auto next =
          start + std::chrono::duration_cast<Clock::duration>(period * static_cast<double>(k + 1));
      while (Clock::now() < next) {
        listen(std::chrono::duration_cast<std::chrono::microseconds>(next - Clock::now()), 0);
      }
    }
  }
  const auto linger_end = Clock::now() + options.linger;
  while (Clock::now() < linger_end) {
    listen(std::chrono::duration_cast<std::chrono::microseconds>(linger_end - Clock::now()), 0);
  }
  out.frames_acknowledged = static_cast<long long>(acknowledged.size());
  out.elapsed_s = std::chrono::duration<double>(Clock::now() - start).count();
  return out;
}

}  // namespace caligo::host
