// What the frame loop drives a projector through: a display list committed for the projector's
// next field, pacing by seeing it drawn, parameters, the last answers and the counts. Two kinds:
// caligo's own protocol to projector firmware (projector_link.hpp) and a laser DAC's
// (ether_dream_link.hpp), each behind its own transport.
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "caligo/protocol/messages.hpp"

namespace caligo::host {

class LinkError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct LinkStats {
  std::uint64_t committed = 0, acked = 0, drawn = 0, lost = 0;
  std::uint64_t retransmits = 0, refused = 0;  // commits sent again; NAKs and timeouts seen
  std::uint64_t heartbeats = 0, status_requests = 0;
  double latency_p50_s = 0.0, latency_p99_s = 0.0, latency_max_s = 0.0;  // commit → ACK
};

class FieldLink {
 public:
  virtual ~FieldLink() = default;

  // Commits a display list for the projector's next field (an empty list parks the beam) and
  // returns its id (1, 2, ...). LinkError when it exceeds the projector's point limit.
  virtual std::uint32_t commit(std::span<const protocol::WirePoint> points) = 0;
  // Reads what the projector sent and keeps the link alive, for at most `timeout` (0: what is
  // there now).
  virtual void poll(std::chrono::milliseconds timeout) = 0;
  // Field-clock pacing: waits until list `id` has been seen drawn, `limit` has passed, or the
  // list cannot be drawn. Returns whether it was seen.
  virtual bool wait_drawn(std::uint32_t id, std::chrono::milliseconds limit) = 0;
  // PARAM_SET (blank, mode, intensity step) or what stands for it; LinkError when refused or
  // unanswered within `limit`.
  virtual void set_parameter(protocol::Parameter parameter, std::int32_t value,
                             std::chrono::milliseconds limit = std::chrono::milliseconds(200)) = 0;
  // The last answers: waits up to `limit` for the last list to be seen drawn, then counts what
  // was never seen drawn as lost.
  virtual void finish(std::chrono::milliseconds limit) = 0;

  // How long after its commit a list may take to be drawn on this projector, at most, in the
  // normal course (a DAC's buffer ahead of its beam): the frame loop waits at least this long
  // to see the last list drawn before committing the next. 0: the loop's own wait.
  [[nodiscard]] virtual std::chrono::milliseconds drawn_within() const {
    return std::chrono::milliseconds(0);
  }

  [[nodiscard]] virtual LinkStats stats() const = 0;
  [[nodiscard]] virtual std::uint32_t newest() const = 0;
  [[nodiscard]] virtual std::string name() const = 0;
  // The device's own counts, by name with their unit where they have one (what `caligo send` and
  // `caligo run` print for the link beside its LinkStats).
  using DeviceCount = std::pair<std::string, std::variant<std::int64_t, double>>;
  [[nodiscard]] virtual std::vector<DeviceCount> device_counts() const = 0;
  // The link failed (the projector gone, the cable pulled, the DAC stopped): why. From then on
  // the link is inert — commits are counted, and lost — so that one projector's failure does not
  // stop the others' frame loop.
  [[nodiscard]] virtual std::optional<std::string> failure() const = 0;
};

}  // namespace caligo::host
