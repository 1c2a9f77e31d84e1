// caligo as a CIGI 3.3 image generator (`caligo ig`; the mapping in docs/cigi.md). A simulator
// host sends, each of its frames, an IG Control and what changed: the ownship (entity 0), the
// pilot's eye in the cockpit (View Control), the date and time (Celestial Sphere Control), the
// visibility (Atmosphere Control, and Weather Control's ground-fog layer), the runway light steps
// and the calligraphic switch (Component Control, caligo's components below). IgSession keeps
// that state and turns it into the frame's eye and conditions; run_image_generator receives the
// datagrams, answers each host frame with a Start of Frame, runs the hybrid frame and commits
// each channel's display list to its projector.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "caligo/core/conditions.hpp"
#include "caligo/core/scene.hpp"
#include "caligo/geodesy/geodesy.hpp"
#include "caligo/host/frame_loop.hpp"
#include "caligo/host/hybrid_host.hpp"
#include "caligo/host/projector_link.hpp"
#include "caligo/protocol/cigi.hpp"
#include "caligo/protocol/udp.hpp"

namespace caligo::host {

// What the host's visibility means (docs/cigi.md says why RVR is the default).
enum class VisibilityMeaning { rvr, mor };

// caligo's components, class System (13): the runway light step of a circuit (instance: the
// scene's circuit index, or kAllCircuits; state: step 1..5) and the calligraphic path (instance
// 0; state 0 off: every light raster, 1 on).
inline constexpr std::uint8_t kSystemComponentClass = 13;
inline constexpr std::uint16_t kLightStepComponent = 1;
inline constexpr std::uint16_t kCalligraphicComponent = 2;
inline constexpr std::uint16_t kAllCircuits = 0xffff;

struct IgSessionOptions {
  VisibilityMeaning visibility_is = VisibilityMeaning::rvr;
};

class IgSession {
 public:
  // `base`: the conditions before the host says otherwise (the command line's). `threshold`
  // must outlive the session.
  IgSession(const Scene& scene, const ThresholdModel& threshold, ConditionInputs base,
            IgSessionOptions options = {});

  // A host message's packets, in order (the decoder has checked them), received at `now_s` (the
  // IG's clock, seconds; the time the ownship's rates run from).
  void apply(const protocol::cigi::DecodedMessage& message, double now_s = 0.0);

  [[nodiscard]] protocol::cigi::IgMode mode() const { return mode_; }
  [[nodiscard]] bool operating() const;
  // Whether the ownship has been placed (no frame is drawn before).
  [[nodiscard]] bool ready() const { return ownship_.has_value(); }
  [[nodiscard]] std::uint32_t host_frame() const { return host_frame_; }
  [[nodiscard]] std::int8_t database() const { return database_; }
  // The eye; at `now_s` (the IG's clock), later than the ownship's last Entity Control, moved
  // on by its Rate Control (entity 0): linear rates in the local level frame (x north, y east,
  // z down) or, with the Local coordinate system, in the body axes; angular rates added to yaw,
  // pitch and roll. The time moved is the host's: see host_time_s.
  [[nodiscard]] EyePoint eye(std::optional<double> now_s = std::nullopt) const;
  // The host's clock at the IG's `now_s`, seconds, when the host's IG Control carries a valid
  // timestamp: the timestamp read against the IG's clock with the least delay seen (a datagram
  // late on the network moves no eye back); the IG's own clock when it carries none.
  [[nodiscard]] double host_time_s(double now_s) const;
  [[nodiscard]] const ConditionInputs& inputs() const { return inputs_; }
  // The conditions of the state (resolved again only when a setting changed). A setting that no
  // atmosphere gives keeps the conditions before it, and says so in a message.
  const Conditions& conditions();
  [[nodiscard]] bool calligraphic() const { return calligraphic_; }
  // Messages for the host (sent as IG Message packets with the next Start of Frame).
  std::vector<std::string> take_messages();
  // Packets applied, and those read but not used (another entity, another class, ...).
  [[nodiscard]] std::uint64_t applied() const { return applied_; }
  [[nodiscard]] std::uint64_t ignored() const { return ignored_; }
  [[nodiscard]] const geodesy::SceneFrame& frame() const { return frame_; }

 private:
  void apply(const protocol::cigi::Packet& p);
  // One packet kind each (image_generator.cpp); a packet the session does not use (Environmental
  // Region Control, View Definition, what only an IG sends: docs/cigi.md) is ignored.
  enum class Taken { applied, ignored, counted };
  Taken take(const protocol::cigi::IgControl& c);
  Taken take(const protocol::cigi::EntityControl& e);
  Taken take(const protocol::cigi::ViewControl& v);
  Taken take(const protocol::cigi::CelestialSphereControl& s);
  Taken take(const protocol::cigi::AtmosphereControl& a);
  Taken take(const protocol::cigi::WeatherControl& w);
  Taken take(const protocol::cigi::ComponentControl& c);
  Taken take(const protocol::cigi::ShortComponentControl& c);
  Taken take(const protocol::cigi::RateControl& r);
  template <class Unused>
  Taken take(const Unused&) {
    return Taken::ignored;
  }
  void reset();
  void component(std::uint8_t cls, std::uint16_t id, std::uint16_t instance, std::uint8_t state);
  void say(std::string text);
  void update_visibility();

  const Scene& scene_;
  const ThresholdModel& threshold_;
  ConditionInputs base_, inputs_;
  IgSessionOptions options_;
  geodesy::SceneFrame frame_;
  protocol::cigi::IgMode mode_ = protocol::cigi::IgMode::reset_standby;
  std::uint32_t host_frame_ = 0;
  std::int8_t database_ = 0;
  // The ownship as the host placed it, at host time `at_s`.
  struct Ownship {
    geodesy::GeodeticPoint at;
    geodesy::Attitude attitude;
    double at_s = 0.0;
  };
  // The ownship moved on by its rates to host time `t_s`.
  [[nodiscard]] Ownship moved(const Ownship& o, double t_s) const;
  void read_timestamp(const protocol::cigi::IgControl& c);

  // The host's timestamps against the IG's clock (IG Control, 10 µs units, wrapping at 2^32).
  struct HostClock {
    bool running = false;
    std::uint32_t last_10us = 0;
    double host_s = 0.0;       // the latest timestamp, unwrapped, seconds
    double offset_s = 0.0;     // IG time less host time: the least delay seen, as it leaks
    double offset_at_s = 0.0;  // the IG time the offset was set
    // The offset at IG time `now_s`, grown by its leak since it was set.
    [[nodiscard]] double leaked_offset_s(double now_s) const;
  };

  std::optional<Ownship> ownship_;
  std::optional<protocol::cigi::RateControl> ownship_rates_;
  HostClock host_clock_;
  double now_s_ = 0.0;      // while a message is applied: its arrival on the IG's clock
  double message_s_ = 0.0;  // and its time on the host's
  geodesy::BodyOffset view_;
  std::optional<double> global_visibility_m_;
  std::optional<protocol::cigi::WeatherControl> ground_fog_;
  bool calligraphic_ = true;
  std::optional<ConditionInputs> resolved_for_;
  Conditions conditions_;
  std::vector<std::string> messages_;
  std::uint64_t applied_ = 0, ignored_ = 0;
};

enum class SyncMode {
  host,  // one frame per IG Control received
  free,  // frames at the IG's own rate, with the latest state
};

struct IgLoopOptions {
  protocol::UdpEndpoint listen{0x7f000001, 8004};
  // Start of Frame goes to the host's address at this port; 0: to the port the host sent from.
  std::uint16_t host_port = 8005;
  SyncMode sync = SyncMode::host;
  double free_rate_hz = 60.0;
  long long host_frames = 0;  // stop after this many host frames; 0: until stopped
  bool video = false;
  std::chrono::milliseconds field_wait{50};
  std::chrono::milliseconds finish_wait{300};
  std::optional<std::string> capture;  // a libpcap file of every datagram in and out
  // Called once the CIGI port is bound, with its address and port (port 0 asks for any).
  std::function<void(const protocol::UdpEndpoint&)> on_listening;
  void validate() const;  // std::invalid_argument naming the field
};

// What each IG frame hands to the caller.
struct IgFrame {
  LoopFrame loop;  // number: the IG frame; eye, inputs, conditions, the host frame made
  std::uint32_t host_frame = 0;
  std::uint32_t ig_frame = 0;
  std::uint64_t cigi_packets = 0, cigi_bad = 0;  // so far
  bool calligraphic = true;
};

struct IgSummary {
  long long host_frames = 0;  // IG Controls received
  long long ig_frames = 0;    // frames drawn
  // Host frames answered but not drawn: the next had already come (--sync host behind its host).
  long long frames_skipped = 0;
  long long sof_sent = 0;
  std::uint64_t cigi_packets = 0;  // packets in the datagrams accepted
  std::uint64_t cigi_bad = 0;      // datagrams dropped
  std::uint64_t cigi_skipped = 0;  // packets of ids not read, skipped by their size
  std::uint64_t cigi_ignored = 0;  // packets read but not used
  std::map<std::string, std::uint64_t> bad_reasons;
  std::vector<std::string> messages;  // every IG Message sent
  double sof_latency_p50_s = 0.0, sof_latency_p99_s = 0.0, sof_latency_max_s = 0.0;
  LinkStats total;
  std::vector<LinkStats> links;
  std::vector<std::string> link_errors;
  bool interrupted = false;
  double elapsed_s = 0.0;
};

// Runs the IG until `options.host_frames` host frames or `stop`. `raster_only`, when given, is
// the host to draw with while the calligraphic switch is off (the same channels, every light
// raster). Throws std::runtime_error when the CIGI port cannot be bound.
IgSummary run_image_generator(const HybridHost& hybrid, const HybridHost* raster_only,
                              IgSession& session, std::span<const std::unique_ptr<FieldLink>> links,
                              const IgLoopOptions& options, const std::atomic<bool>& stop,
                              const std::function<void(const IgFrame&)>& on_frame = {});

}  // namespace caligo::host
