// A small CIGI 3.3 host (`caligo cigi-host`): for tests, and for an instructor without a
// simulator. Each host frame is one datagram: IG Control (operate, the frame number, the last IG
// frame heard), the ownship's Entity Control along a trajectory (the eye's position and attitude
// in the scene frame, turned into WGS-84 and the local level frame) and its Rate Control (the
// velocity to the next frame's position, north/east/down), and — on the first frame and
// once a second after — the environment: the eye's View Control (zero offsets), Celestial Sphere
// Control (the date and time), Atmosphere Control (the visibility) and, when given, the light
// step of every circuit (caligo's Component Control).
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <vector>

#include "caligo/core/time.hpp"
#include "caligo/geodesy/geodesy.hpp"
#include "caligo/host/timeline.hpp"
#include "caligo/protocol/cigi.hpp"
#include "caligo/protocol/udp.hpp"

namespace caligo::host {

struct CigiHostScript {
  double rate_hz = 60.0;
  double visibility_m = 365.76;   // 1200 ft
  std::optional<UtcTime> time;    // none: the Celestial Sphere packet says the date is not valid
  std::optional<int> light_step;  // 1..5 for every circuit; none: not sent
  protocol::cigi::ByteOrder order = protocol::cigi::ByteOrder::big;
  void validate() const;  // std::invalid_argument naming the field
};

// What host frame `k` (0-based; its number on the wire is k + 1) sends.
struct HostFrameSent {
  std::uint32_t host_frame = 0;
  double t_s = 0.0;
  EyePoint eye;                    // meant, in the scene frame
  geodesy::GeodeticPoint ownship;  // sent
  geodesy::Attitude attitude;      // sent
};

std::vector<std::uint8_t> host_datagram(const CigiHostScript& script,
                                        const geodesy::SceneFrame& frame,
                                        const Trajectory& trajectory, long long k,
                                        std::uint32_t last_ig_frame, HostFrameSent* sent = nullptr);

enum class HostPace {
  realtime,        // one frame each 1 / rate seconds of the wall clock
  start_of_frame,  // the next frame once the IG's Start of Frame for this one has come (at
                   // most 100 ms), the script's clock still advancing 1 / rate a frame
};

struct CigiHostOptions {
  std::vector<protocol::UdpEndpoint> to;           // every IG of the simulator
  protocol::UdpEndpoint listen{0x7f000001, 8005};  // where Start of Frame comes back
  long long frames = 0;                            // 0: the trajectory's length
  HostPace pace = HostPace::realtime;
  std::chrono::milliseconds linger{200};  // after the last frame, for the last Start of Frame
};

struct CigiHostSummary {
  long long frames_sent = 0;
  long long sof_received = 0;         // from all IGs
  long long frames_acknowledged = 0;  // host frames some IG's Start of Frame named
  std::uint64_t bad_datagrams = 0;
  std::vector<std::string> ig_messages;
  bool interrupted = false;
  double elapsed_s = 0.0;
};

CigiHostSummary run_cigi_host(const CigiHostScript& script, const geodesy::SceneFrame& frame,
                              const Trajectory& trajectory, const CigiHostOptions& options,
                              const std::atomic<bool>& stop,
                              const std::function<void(const HostFrameSent&)>& on_frame = {});

}  // namespace caligo::host
