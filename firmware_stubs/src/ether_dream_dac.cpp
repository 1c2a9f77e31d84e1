#include "caligo/firmware/ether_dream_dac.hpp"

#include <algorithm>
#include <chrono>

namespace caligo::firmware {

namespace ed = protocol::ether_dream;

namespace {

constexpr std::size_t kLongestCommand =
    ed::kDataHeaderBytes + std::size_t{0xFFFF} * ed::kPointBytes;
constexpr std::uint16_t kPlaybackShutterOpen = 1U << 0;
constexpr std::uint16_t kPlaybackUnderflow = 1U << 1;
constexpr std::uint16_t kLightEngineNetworkStop = 1U << 0;
constexpr std::uint16_t kLightEngineInterlock = 1U << 3;  // the light engine's own stop

// How many bytes the command that `prefix` begins needs in all, as far as the prefix tells (a
// data command's count comes with its first three bytes).
std::size_t command_bytes(std::span<const std::uint8_t> prefix) {
  switch (prefix[0]) {
    case 'b':
      return ed::kBeginBytes;
    case 'q':
      return ed::kQueueRateBytes;
    case 'd':
      if (prefix.size() < ed::kDataHeaderBytes) return ed::kDataHeaderBytes;
      return ed::kDataHeaderBytes +
             std::size_t{static_cast<std::uint16_t>(prefix[1] | (prefix[2] << 8))} *
                 ed::kPointBytes;
    default:
      return 1;
  }
}

}  // namespace

EtherDreamDac::EtherDreamDac(const EtherDreamDacConfig& config)
    : config_(config), ring_(std::max<std::size_t>(config.buffer_capacity, 1)) {
  partial_.reserve(kLongestCommand);
  status_.protocol = 0;
}

void EtherDreamDac::reply(std::vector<std::uint8_t>& replies, ed::Response r,
                          std::uint8_t command) {
  if (r != ed::Response::ack) ++counters_.naks;
  status_.buffer_fullness = static_cast<std::uint16_t>(count_);
  ed::encode_response(replies, ed::DacResponse{r, command, status_});
}

void EtherDreamDac::greet(std::vector<std::uint8_t>& replies) const {
  ed::DacStatus s = status_;
  s.buffer_fullness = static_cast<std::uint16_t>(count_);
  ed::encode_response(replies, ed::DacResponse{ed::Response::ack, '?', s});
}

ed::Broadcast EtherDreamDac::broadcast() const {
  ed::Broadcast b;
  b.mac = config_.mac;
  b.hardware_revision = config_.hardware_revision;
  b.software_revision = config_.software_revision;
  b.buffer_capacity = config_.buffer_capacity;
  b.max_point_rate = config_.max_point_rate;
  b.status = status_;
  b.status.buffer_fullness = static_cast<std::uint16_t>(count_);
  return b;
}

void EtherDreamDac::disconnect() {
  status_.playback = ed::PlaybackState::idle;
  status_.playback_flags &= static_cast<std::uint16_t>(~kPlaybackShutterOpen);
  count_ = head_ = 0;
  rate_count_ = rate_head_ = 0;
  partial_.clear();
  clock_s_ = 0.0;
}

void EtherDreamDac::halt() {
  status_.light_engine = ed::LightEngineState::emergency_stop;
  status_.playback = ed::PlaybackState::idle;
  status_.playback_flags &= static_cast<std::uint16_t>(~kPlaybackShutterOpen);
  count_ = head_ = 0;
}

void EtherDreamDac::trip_emergency_stop() {
  ++counters_.emergency_stops;
  status_.light_engine_flags |= kLightEngineInterlock;
  halt();
}

void EtherDreamDac::execute(const ed::ParsedCommand& c, std::vector<std::uint8_t>& replies) {
  const auto byte = static_cast<std::uint8_t>(c.command);
  const bool stopped = status_.light_engine == ed::LightEngineState::emergency_stop;
  const auto valid_rate = [&](std::uint32_t r) { return r > 0 && r <= config_.max_point_rate; };
  switch (c.command) {
    case ed::Command::ping:
      return reply(replies, ed::Response::ack, byte);
    case ed::Command::prepare:
      if (stopped) return reply(replies, ed::Response::nak_stop, byte);
      if (status_.playback != ed::PlaybackState::idle)
        return reply(replies, ed::Response::nak_invalid, byte);
      status_.playback = ed::PlaybackState::prepared;
      status_.playback_flags = 0;
      count_ = head_ = 0;
      rate_count_ = rate_head_ = 0;
      head_rate_taken_ = false;
      status_.point_count = 0;
      return reply(replies, ed::Response::ack, byte);
    case ed::Command::begin:
      if (stopped) return reply(replies, ed::Response::nak_stop, byte);
      if (status_.playback != ed::PlaybackState::prepared || !valid_rate(c.point_rate)) {
        return reply(replies, ed::Response::nak_invalid, byte);
      }
      status_.playback = ed::PlaybackState::playing;
      status_.playback_flags |= kPlaybackShutterOpen;
      status_.point_rate = c.point_rate;
      last_rate_ = c.point_rate;
      clock_s_ = 0.0;
      return reply(replies, ed::Response::ack, byte);
    case ed::Command::queue_rate:
      if (stopped) return reply(replies, ed::Response::nak_stop, byte);
      if (status_.playback == ed::PlaybackState::idle || !valid_rate(c.point_rate)) {
        return reply(replies, ed::Response::nak_invalid, byte);
      }
      if (rate_count_ == rate_queue_.size()) return reply(replies, ed::Response::nak_full, byte);
      rate_queue_[(rate_head_ + rate_count_++) % rate_queue_.size()] = c.point_rate;
      return reply(replies, ed::Response::ack, byte);
    case ed::Command::data: {
      if (stopped) return reply(replies, ed::Response::nak_stop, byte);
      if (status_.playback == ed::PlaybackState::idle) {
        return reply(replies, ed::Response::nak_invalid, byte);
      }
      if (c.point_count > ring_.size() - count_) {
        ++counters_.overflows;
        return reply(replies, ed::Response::nak_full, byte);
      }
      for (std::size_t k = 0; k < c.point_count; ++k) {
        const ed::Point p =
            ed::decode_point(c.points.subspan(k * ed::kPointBytes).first<ed::kPointBytes>());
        ring_[(head_ + count_++) % ring_.size()] = p;
        if (observer_ != nullptr) observer_(observer_context_, p);
      }
      counters_.points_received += c.point_count;
      return reply(replies, ed::Response::ack, byte);
    }
    case ed::Command::stop:
      if (status_.playback == ed::PlaybackState::idle)
        return reply(replies, ed::Response::nak_invalid, byte);
      status_.playback = ed::PlaybackState::idle;
      status_.playback_flags &= static_cast<std::uint16_t>(~kPlaybackShutterOpen);
      count_ = head_ = 0;
      return reply(replies, ed::Response::ack, byte);
    case ed::Command::emergency_stop:
      ++counters_.emergency_stops;
      status_.light_engine_flags |= kLightEngineNetworkStop;
      halt();
      return reply(replies, ed::Response::ack, byte);
    case ed::Command::clear_emergency_stop:
      status_.light_engine = ed::LightEngineState::ready;
      status_.light_engine_flags = 0;
      return reply(replies, ed::Response::ack, byte);
  }
}

std::size_t EtherDreamDac::receive(std::span<const std::uint8_t> bytes,
                                   std::vector<std::uint8_t>& replies) {
  std::size_t done = 0;
  // First the command left whole-less by the last call: only the bytes it still needs.
  while (!partial_.empty() && !bytes.empty()) {
    const std::size_t want = command_bytes(partial_) - partial_.size();
    const std::size_t n = std::min(want, bytes.size());
    partial_.insert(partial_.end(), bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(n));
    bytes = bytes.subspan(n);
    const ed::ParsedCommand c = ed::parse_command(partial_);
    if (c.status == ed::ParseStatus::complete) {
      execute(c, replies);
      ++done;
      partial_.clear();
    }
  }
  while (!bytes.empty()) {
    const ed::ParsedCommand c = ed::parse_command(bytes);
    if (c.status == ed::ParseStatus::need_more) {
      partial_.assign(bytes.begin(), bytes.end());  // shorter than the longest command: reserved
      break;
    }
    if (c.status == ed::ParseStatus::invalid) {
      ++counters_.invalid_bytes;
      reply(replies, ed::Response::nak_invalid, bytes[0]);
    } else {
      execute(c, replies);
    }
    ++done;
    bytes = bytes.subspan(c.consumed);
  }
  return done;
}

bool EtherDreamDac::next_due(ed::Point& p) {
  if (status_.playback != ed::PlaybackState::playing) return false;
  if (count_ > 0 && !head_rate_taken_ && (ring_[head_].control & ed::kRateChangeBit) != 0 &&
      rate_count_ > 0) {
    status_.point_rate = rate_queue_[rate_head_];
    last_rate_ = status_.point_rate;
    rate_head_ = (rate_head_ + 1) % rate_queue_.size();
    --rate_count_;
    head_rate_taken_ = true;
  }
  if (clock_s_ * status_.point_rate < 1.0) return false;
  if (count_ == 0) {
    // Run dry while playing: the DAC stops and says so.
    ++counters_.underruns;
    status_.playback = ed::PlaybackState::idle;
    status_.playback_flags = static_cast<std::uint16_t>(
        (status_.playback_flags & ~kPlaybackShutterOpen) | kPlaybackUnderflow);
    clock_s_ = 0.0;
    return false;
  }
  clock_s_ -= 1.0 / status_.point_rate;
  p = ring_[head_];
  head_ = (head_ + 1) % ring_.size();
  head_rate_taken_ = false;
  --count_;
  ++counters_.points_played;
  ++status_.point_count;
  status_.buffer_fullness = static_cast<std::uint16_t>(count_);
  return true;
}

std::string serve_ether_dream(protocol::Transport& link, EtherDreamDac& dac,
                              const std::atomic<bool>& stop, const EtherDreamFaults& faults,
                              PlayedObserver played, void* played_context) {
  using Clock = std::chrono::steady_clock;
  std::vector<std::uint8_t> buf(64 * 1024), replies;
  replies.reserve(64 * 1024);
  std::uint64_t commands = 0;
  std::string gone;
  dac.greet(replies);
  auto last = Clock::now();
  try {
    link.send(replies);
    while (!stop) {
      const std::size_t n = link.receive(buf, std::chrono::milliseconds(1));
      replies.clear();
      if (n > 0) commands += dac.receive(std::span(buf.data(), n), replies);
      const auto now = Clock::now();
      const std::uint64_t before = dac.counters().points_played;
      dac.play(std::chrono::duration<double>(now - last).count(), [&](const ed::Point& p) {
        if (played != nullptr) played(played_context, p);
      });
      last = now;
      const std::uint64_t limit = faults.emergency_stop_after_points;
      if (limit > 0 && before < limit && dac.counters().points_played >= limit) {
        dac.trip_emergency_stop();
      }
      const bool silent =
          faults.silent_after_commands > 0 && commands > faults.silent_after_commands;
      if (!replies.empty() && !silent) link.send(replies);
    }
  } catch (const protocol::TransportError& e) {
    gone = e.what();
  }
  dac.disconnect();
  return gone;
}

}  // namespace caligo::firmware
