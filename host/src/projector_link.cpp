#include "caligo/host/projector_link.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <variant>

#include "caligo/protocol/codec.hpp"

namespace caligo::host {

using namespace std::chrono_literals;

ProjectorLink::ProjectorLink(std::unique_ptr<protocol::Transport> transport, LinkOptions options)
    : transport_(std::move(transport)), options_(options), buf_(64 * 1024) {
  if (!transport_) throw LinkError("projector link: no transport");
  send(protocol::encode_frame(protocol::Hello{protocol::kVersion, options_.max_version},
                              sequence_++));
  const auto until = Clock::now() + options_.hello_timeout;
  bool answered = false;
  while (!answered && !failure_ && Clock::now() < until) {
    std::size_t n = 0;
    try {
      n = transport_->receive(buf_, 10ms);
    } catch (const protocol::TransportError& e) {
      failure_ = e.what();
    }
    if (n == 0) continue;
    reader_.feed(std::span(buf_.data(), n));
    while (auto d = reader_.next()) {
      if (const auto* c = std::get_if<protocol::Capabilities>(&d->message)) {
        caps_ = *c;
        answered = true;
      }
    }
  }
  if (failure_) throw LinkError(transport_->name() + ": " + *failure_);
  if (!answered) {
    throw LinkError(transport_->name() + ": no CAPABILITIES answer to HELLO within " +
                    std::to_string(options_.hello_timeout.count()) + " ms");
  }
  if (caps_.version < protocol::kVersion || caps_.version > options_.max_version) {
    throw LinkError(transport_->name() + ": the projector answered protocol version " +
                    std::to_string(caps_.version) + " to a HELLO for 1.." +
                    std::to_string(options_.max_version) +
                    (caps_.version == 0 ? " (none in common)" : ""));
  }
  version_ = static_cast<std::uint8_t>(caps_.version);
  points_per_chunk_ = std::max<std::size_t>(
      1, (std::min<std::size_t>(caps_.max_chunk_payload, protocol::kMaxPayload) -
          protocol::kChunkHeadSize) /
             protocol::point_size(version_));
}

void ProjectorLink::send(std::span<const std::uint8_t> bytes) {
  if (failure_) return;
  try {
    transport_->send(bytes);
  } catch (const protocol::TransportError& e) {
    failure_ = e.what();
  }
  last_sent_ = Clock::now();
}

std::uint32_t ProjectorLink::commit(std::span<const protocol::WirePoint> points) {
  if (points.size() > caps_.max_points) {
    throw LinkError(transport_->name() + ": a list of " + std::to_string(points.size()) +
                    " points; the projector takes at most " + std::to_string(caps_.max_points));
  }
  newest_points_.assign(points.begin(), points.end());
  // An empty field is the beam parked: one blanked point at the centre.
  if (newest_points_.empty()) newest_points_.push_back({0, 0, 0, true});
  const std::uint32_t id = ++newest_;
  ++counts_.committed;
  forget_old();
  send_list(id);
  return id;
}

void ProjectorLink::forget_old() {
  if (newest_ <= kWindow) return;
  const std::uint32_t oldest = newest_ - kWindow;  // ids below it are forgotten
  acked_.erase(acked_.begin(), acked_.lower_bound(oldest));
  drawn_.erase(drawn_.begin(), drawn_.lower_bound(oldest));
  resent_.erase(resent_.begin(), resent_.lower_bound(oldest));
}

void ProjectorLink::add_latency(double seconds) {
  const double bin = std::floor(std::log(std::max(seconds, 1e-6) / 1e-6) / std::log(1.01));
  const auto k = static_cast<std::size_t>(std::clamp(bin, 0.0, kLatencyBins - 1.0));
  ++latency_bins_[k];
  ++latencies_;
  latency_max_s_ = std::max(latency_max_s_, seconds);
}

double ProjectorLink::latency_quantile(double q) const {
  if (latencies_ == 0) return 0.0;
  // The sample of rank floor(q (n - 1)), as a sorted list would give it, to within its bin: the
  // bin's geometric centre (0.5 % off at most), never above the largest seen.
  const auto rank = static_cast<std::uint64_t>(q * static_cast<double>(latencies_ - 1));
  std::uint64_t below = 0;
  for (int k = 0; k < kLatencyBins; ++k) {
    below += latency_bins_[static_cast<std::size_t>(k)];
    if (below > rank) return std::min(1e-6 * std::pow(1.01, k + 0.5), latency_max_s_);
  }
  return latency_max_s_;
}

void ProjectorLink::send_list(std::uint32_t id) {
  const std::uint32_t field_now = status_ ? status_->field : 0;
  std::uint32_t commit_seq = 0;
  std::vector<std::uint8_t> out = protocol::encode_display_list(
      newest_points_, id, field_now + 1, points_per_chunk_, sequence_, &commit_seq, version_);
  commits_[commit_seq] = {id, Clock::now()};
  const auto s = protocol::encode_frame(protocol::StatusRequest{}, sequence_++);
  out.insert(out.end(), s.begin(), s.end());
  ++counts_.status_requests;
  send(out);
}

void ProjectorLink::read(std::chrono::milliseconds timeout) {
  if (failure_) return;
  std::size_t n = 0;
  try {
    n = transport_->receive(buf_, timeout);
  } catch (const protocol::TransportError& e) {
    failure_ = e.what();
    return;
  }
  if (n == 0) {
    // Part of a frame pending and the link quiet for 20 ms: its length was corrupted on the
    // way (a frame split between transfers is never that slow); what follows the next magic is
    // read again.
    const auto now = Clock::now();
    if (reader_.pending() == 0) {
      partial_since_.reset();
    } else if (!partial_since_) {
      partial_since_ = now;
    } else if (now - *partial_since_ >= 20ms) {
      reader_.drop_partial();
      partial_since_.reset();
    }
    return;
  }
  partial_since_.reset();
  reader_.feed(std::span(buf_.data(), n));
  while (auto d = reader_.next()) {
    if (const auto* a = std::get_if<protocol::Ack>(&d->message)) {
      const auto it = commits_.find(a->sequence);
      if (it != commits_.end()) {
        add_latency(std::chrono::duration<double>(Clock::now() - it->second.sent).count());
        if (acked_.insert(it->second.list_id).second) ++acked_count_;
        commits_.erase(it);
      } else if (param_acks_.count(a->sequence) != 0) {
        param_acks_[a->sequence] = 1;
      }
    } else if (const auto* k = std::get_if<protocol::Nak>(&d->message)) {
      const auto it = commits_.find(k->sequence);
      if (it != commits_.end()) {
        refused_.push_back(it->second.list_id);
        ++counts_.refused;
        commits_.erase(it);
      } else if (param_acks_.count(k->sequence) != 0) {
        param_acks_[k->sequence] = -1;
      }
    } else if (const auto* s = std::get_if<protocol::Status>(&d->message)) {
      status_ = *s;
      // A list of this link's (1..newest), within the window, counted once — and only while it
      // is on the beam (not blanked by the watchdog or the host, no test pattern in its place).
      const std::uint32_t id = s->current_list;
      if (id != 0 && s->drawing_current() && id <= newest_ && newest_ - id < kWindow &&
          drawn_.insert(id).second) {
        ++drawn_count_;
      }
    }
  }
}

void ProjectorLink::resend_refused() {
  const auto now = Clock::now();
  for (auto it = commits_.begin(); it != commits_.end();) {
    if (now - it->second.sent > options_.commit_timeout) {
      refused_.push_back(it->second.list_id);
      ++counts_.refused;
      it = commits_.erase(it);
    } else {
      ++it;
    }
  }
  // Only the newest list is worth sending again: an older one would supersede a newer.
  for (const std::uint32_t id : refused_) {
    if (id != newest_ || acked_.count(id) != 0) continue;
    if (resent_[id] < options_.max_retransmits) {
      ++resent_[id];
      ++counts_.retransmits;
      send_list(id);
    } else {
      given_up_ = id;  // refused every time: not worth waiting for
    }
  }
  refused_.clear();
}

void ProjectorLink::heartbeat_if_due() {
  const auto now = Clock::now();
  if (now - last_sent_ < options_.heartbeat_period) return;
  const auto clock_ns = static_cast<std::uint64_t>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(now.time_since_epoch()).count());
  send(protocol::encode_frame(protocol::Heartbeat{clock_ns}, sequence_++));
  ++counts_.heartbeats;
}

void ProjectorLink::poll(std::chrono::milliseconds timeout) {
  read(timeout);
  resend_refused();
  heartbeat_if_due();
}

bool ProjectorLink::wait_drawn(std::uint32_t id, std::chrono::milliseconds limit) {
  const auto until = Clock::now() + limit;
  auto ask = Clock::now();
  while (drawn_.count(id) == 0) {
    const auto now = Clock::now();
    if (now >= until || given_up_ == id || failure_) return false;
    if (now >= ask) {
      send(protocol::encode_frame(protocol::StatusRequest{}, sequence_++));
      ++counts_.status_requests;
      ask = now + options_.status_period;
    }
    poll(1ms);
  }
  return true;
}

void ProjectorLink::set_parameter(protocol::Parameter parameter, std::int32_t value,
                                  std::chrono::milliseconds limit) {
  const std::uint32_t seq = sequence_++;
  param_acks_[seq] = 0;
  send(protocol::encode_frame(protocol::ParamSet{parameter, value}, seq,
                              protocol::kFlagAckRequested));
  const auto until = Clock::now() + limit;
  while (param_acks_[seq] == 0 && Clock::now() < until && !failure_) poll(1ms);
  const std::int32_t answer = param_acks_[seq];
  param_acks_.erase(seq);
  if (failure_) throw LinkError(transport_->name() + ": " + *failure_);
  if (answer != 1) {
    throw LinkError(transport_->name() + ": PARAM_SET " +
                    std::to_string(static_cast<int>(parameter)) + " = " + std::to_string(value) +
                    (answer < 0 ? " refused" : " unanswered"));
  }
}

void ProjectorLink::finish(std::chrono::milliseconds limit) {
  if (newest_ != 0 && !failure_) wait_drawn(newest_, limit);
}

std::vector<FieldLink::DeviceCount> ProjectorLink::device_counts() const {
  const auto n = [&](auto f) { return status_ ? static_cast<std::int64_t>(f(*status_)) : 0; };
  return {{"protocol_version", std::int64_t{version_}},
          {"projector_fields_drawn", n([](const protocol::Status& st) { return st.fields_drawn; })},
          {"projector_lists_lost", n([](const protocol::Status& st) { return st.lists_lost; })},
          {"projector_frames_rejected",
           n([](const protocol::Status& st) { return st.frames_rejected; })},
          {"projector_watchdog_blanks",
           n([](const protocol::Status& st) { return st.watchdog_blanks; })}};
}

LinkStats ProjectorLink::stats() const {
  LinkStats s = counts_;
  s.acked = acked_count_;
  s.drawn = drawn_count_;
  s.lost = s.committed - s.drawn;
  s.latency_p50_s = latency_quantile(0.5), s.latency_p99_s = latency_quantile(0.99);
  s.latency_max_s = latency_max_s_;
  return s;
}

}  // namespace caligo::host
