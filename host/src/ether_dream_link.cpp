#include "caligo/host/ether_dream_link.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace caligo::host {

namespace ed = protocol::ether_dream;
using Clock = std::chrono::steady_clock;

namespace {

constexpr std::uint16_t kPlaybackUnderflow = 1U << 1;

std::string command_name(ed::Command c) {
  switch (c) {
    case ed::Command::prepare:
      return "prepare";
    case ed::Command::begin:
      return "begin";
    case ed::Command::queue_rate:
      return "queue rate";
    case ed::Command::data:
      return "data";
    case ed::Command::stop:
      return "stop";
    case ed::Command::emergency_stop:
      return "emergency stop";
    case ed::Command::clear_emergency_stop:
      return "clear emergency stop";
    case ed::Command::ping:
      return "ping";
  }
  return "?";
}

// Reads exactly out.size() bytes by `deadline`; false when they did not all come.
bool read_exactly(protocol::Transport& t, std::span<std::uint8_t> out, Clock::time_point deadline) {
  std::size_t have = 0;
  while (have < out.size()) {
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
    if (left.count() < 0) return false;
    have += t.receive(out.subspan(have), std::max(left, std::chrono::milliseconds(1)));
  }
  return true;
}

}  // namespace

EtherDreamLink::EtherDreamLink(std::unique_ptr<protocol::Transport> transport,
                               const calligraphic::DacModel& dac,
                               const calligraphic::CalligraphicProjector& projector,
                               EtherDreamLinkOptions options)
    : transport_(std::move(transport)),
      name_(transport_->name()),
      converter_(dac, projector),
      options_(options) {
  std::array<std::uint8_t, ed::kResponseBytes> greeting{};
  try {
    if (!read_exactly(*transport_, greeting, Clock::now() + options_.greeting_timeout)) {
      throw LinkError(name_ + ": no greeting from the DAC within " +
                      std::to_string(options_.greeting_timeout.count()) +
                      " ms (is it an Ether Dream?)");
    }
    status_ = ed::decode_response(greeting).status;
  } catch (const protocol::TransportError& e) {
    throw LinkError(name_ + ": " + e.what());
  } catch (const ed::ParseError& e) {
    throw LinkError(name_ + ": the DAC's greeting: " + e.what());
  }
  if (status_.light_engine == ed::LightEngineState::emergency_stop) {
    throw LinkError(name_ + ": the DAC is in emergency stop (clear it at the DAC)");
  }
  counts_.point_rate = static_cast<std::uint32_t>(std::lround(dac.point_rate_pps));
  counts_.buffer_min = std::numeric_limits<std::uint32_t>::max();
  thread_ = std::thread([this] { stream(); });
}

EtherDreamLink::~EtherDreamLink() {
  stop_thread();
}

void EtherDreamLink::stop_thread() {
  {
    const std::lock_guard lock(mutex_);
    quit_ = true;
    closing_ = true;
  }
  changed_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void EtherDreamLink::fail(const std::string& why) {
  {
    const std::lock_guard lock(mutex_);
    if (!failure_) failure_ = why;
  }
  changed_.notify_all();
}

std::uint32_t EtherDreamLink::commit(std::span<const protocol::WirePoint> points) {
  const calligraphic::DacFieldReport rep = converter_.convert(points, scratch_);
  auto field = std::make_shared<Field>();
  field->points.resize(scratch_.size());
  for (std::size_t k = 0; k < scratch_.size(); ++k) {
    const calligraphic::DacPoint& p = scratch_[k];
    field->points[k] = ed::Point{0, p.x, p.y, p.r, p.g, p.b, p.i, 0, 0};
  }
  std::uint32_t id = 0;
  {
    const std::lock_guard lock(mutex_);
    id = field->id = ++newest_;
    ++stats_.committed;
    counts_.field_points = field->points.size();
    counts_.lights_cut = rep.cut;
    if (std::abs(rep.worst_energy_error) > std::abs(counts_.worst_energy_error)) {
      counts_.worst_energy_error = rep.worst_energy_error;
    }
    if (failure_) return id;      // counted, and lost at the end
    if (pending_) ++stats_.lost;  // replaced before its first points left
    pending_ = std::move(field);
  }
  changed_.notify_all();
  return id;
}

void EtherDreamLink::poll(std::chrono::milliseconds timeout) {
  if (timeout.count() <= 0) return;
  std::unique_lock lock(mutex_);
  changed_.wait_for(lock, timeout, [&] { return failure_.has_value(); });
}

bool EtherDreamLink::wait_drawn(std::uint32_t id, std::chrono::milliseconds limit) {
  std::unique_lock lock(mutex_);
  changed_.wait_for(lock, limit,
                    [&] { return drawn_through_ >= id || failure_.has_value() || quit_; });
  return drawn_through_ >= id;
}

void EtherDreamLink::set_parameter(protocol::Parameter parameter, std::int32_t value,
                                   std::chrono::milliseconds limit) {
  (void)limit;
  if (parameter != protocol::Parameter::blank) {
    throw LinkError(name_ +
                    ": an Ether Dream has no parameter but blank (the light steps are in "
                    "each field's energies)");
  }
  {
    const std::lock_guard lock(mutex_);
    if (failure_) throw LinkError(name_ + ": " + *failure_);
    blank_ = value != 0;
  }
  changed_.notify_all();
}

void EtherDreamLink::set_point_rate(std::uint32_t points_per_second) {
  if (points_per_second == 0) throw LinkError(name_ + ": a point rate must be > 0");
  {
    const std::lock_guard lock(mutex_);
    wanted_rate_ = points_per_second;
  }
  changed_.notify_all();
}

void EtherDreamLink::finish(std::chrono::milliseconds limit) {
  const std::uint32_t id = newest();
  if (id != 0) wait_drawn(id, limit);
  stop_thread();
  const std::lock_guard lock(mutex_);
  stats_.lost = stats_.committed - stats_.drawn;
}

std::chrono::milliseconds EtherDreamLink::drawn_within() const {
  const double field_s = static_cast<double>(converter_.model().points_per_field()) /
                         converter_.model().point_rate_pps;
  return std::chrono::milliseconds(
      static_cast<long long>(std::ceil(2e3 * (options_.buffer_target_s + 2.0 * field_s))));
}

LinkStats EtherDreamLink::stats() const {
  const std::lock_guard lock(mutex_);
  return stats_;
}

std::uint32_t EtherDreamLink::newest() const {
  const std::lock_guard lock(mutex_);
  return newest_;
}

std::optional<std::string> EtherDreamLink::failure() const {
  const std::lock_guard lock(mutex_);
  return failure_;
}

EtherDreamCounts EtherDreamLink::counts() const {
  const std::lock_guard lock(mutex_);
  EtherDreamCounts c = counts_;
  if (c.buffer_min == std::numeric_limits<std::uint32_t>::max()) c.buffer_min = 0;
  return c;
}

ed::DacStatus EtherDreamLink::last_status() const {
  const std::lock_guard lock(mutex_);
  return status_;
}

std::vector<FieldLink::DeviceCount> EtherDreamLink::device_counts() const {
  const EtherDreamCounts c = counts();
  const auto i = [](std::uint64_t v) { return static_cast<std::int64_t>(v); };
  return {{"dac_points_sent", i(c.points_sent)},
          {"dac_points_played", i(c.points_played)},
          {"dac_point_rate_pps", i(c.point_rate)},
          {"dac_buffer_min_points", i(c.buffer_min)},
          {"dac_buffer_max_points", i(c.buffer_max)},
          {"dac_underflows", i(c.underflows)},
          {"dac_restarts", i(c.restarts)},
          {"dac_rate_changes", i(c.rate_changes)},
          {"dac_naks_full", i(c.naks_full)},
          {"dac_naks_invalid", i(c.naks_invalid)},
          {"dac_field_points", i(c.field_points)},
          {"dac_lights_cut", i(c.lights_cut)},
          {"dac_worst_energy_error", c.worst_energy_error}};
}

void EtherDreamLink::account_played(const ed::DacStatus& s) {
  // Under the lock. The DAC counts points played since its last prepare.
  const std::uint64_t played = played_base_ + s.point_count;
  counts_.points_played = played;
  bool drawn = false;
  while (!passes_.empty() && passes_.front().second <= played) {
    drawn_through_ = std::max(drawn_through_, passes_.front().first);
    ++stats_.drawn;
    passes_.pop_front();
    drawn = true;
  }
  if (drawn) changed_.notify_all();
}

bool EtherDreamLink::exchange(std::vector<std::uint8_t>& bytes, ed::Command command,
                              ed::DacResponse& reply) {
  std::array<std::uint8_t, ed::kResponseBytes> in{};
  try {
    transport_->send(bytes);
    if (!read_exactly(*transport_, in, Clock::now() + options_.reply_timeout)) {
      fail("no reply to " + command_name(command) + " within " +
           std::to_string(options_.reply_timeout.count()) + " ms");
      return false;
    }
    reply = ed::decode_response(in);
    ed::check_echo(reply, command);
  } catch (const protocol::TransportError& e) {
    fail(e.what());
    return false;
  } catch (const ed::ParseError& e) {
    fail(std::string("bad reply from the DAC: ") + e.what());
    return false;
  }
  const std::lock_guard lock(mutex_);
  status_ = reply.status;
  if (reply.response == ed::Response::nak_full) ++counts_.naks_full;
  if (reply.response == ed::Response::nak_invalid) ++counts_.naks_invalid;
  account_played(reply.status);
  return true;
}

void EtherDreamLink::stream() {
  const double rate = converter_.model().point_rate_pps;
  // The rate the stream begins at (the model's, or the last asked for) and the one the DAC
  // plays now (its replies'), which the buffer drains at.
  auto begin_rate = static_cast<std::uint32_t>(std::lround(rate));
  double playing_rate = rate;
  bool mark_next = false;  // the next data command's first point takes the queued rate
  std::uint32_t queued_rate = 0;
  const std::size_t capacity = options_.buffer_capacity;
  const std::size_t chunk =
      std::max<std::size_t>(1, std::min(options_.max_command_points, capacity / 2));
  const std::size_t target = std::clamp<std::size_t>(
      static_cast<std::size_t>(std::lround(rate * options_.buffer_target_s)), 2, capacity - 1);
  // Topped up once this many points have drained below the target (not a command a point).
  const std::size_t refill = std::max<std::size_t>(1, target / 4);
  std::vector<std::uint8_t> bytes;
  bytes.reserve(ed::kDataHeaderBytes + chunk * ed::kPointBytes);
  ed::DacResponse reply;
  ed::PlaybackState state = status_.playback;
  std::size_t fullness = status_.buffer_fullness;
  Clock::time_point reply_at = Clock::now();
  bool prepared_once = false;
  const auto note = [&](const ed::DacResponse& r) {
    const bool was_playing = state == ed::PlaybackState::playing;
    state = r.status.playback;
    fullness = r.status.buffer_fullness;
    reply_at = Clock::now();
    const std::lock_guard lock(mutex_);
    if (was_playing && state == ed::PlaybackState::idle &&
        (r.status.playback_flags & kPlaybackUnderflow) != 0) {
      ++counts_.underflows;
    }
    if (r.status.point_rate > 0) counts_.point_rate = r.status.point_rate;
    if (state == ed::PlaybackState::playing && r.command == 'd') {
      counts_.buffer_min = std::min<std::uint32_t>(counts_.buffer_min, r.status.buffer_fullness);
      counts_.buffer_max = std::max<std::uint32_t>(counts_.buffer_max, r.status.buffer_fullness);
    }
    if (r.response == ed::Response::nak_stop) {
      failure_ = "the DAC is in emergency stop (its light engine is stopped; clear it at the DAC)";
      changed_.notify_all();
    }
  };
  while (true) {
    bool blank = false;
    {
      std::unique_lock lock(mutex_);
      if (quit_ || failure_) break;
      blank = blank_;
      // A new list takes over where a pass of the current one ends (its first pass all sent).
      if (pending_ && (!current_ || (first_pass_sent_ && cursor_ == 0))) {
        current_ = std::move(pending_);
        cursor_ = 0;
        first_pass_sent_ = false;
      }
      if (!current_) {
        changed_.wait_for(lock, std::chrono::milliseconds(5));
        continue;
      }
    }
    if (blank) {
      if (state != ed::PlaybackState::idle) {
        bytes.clear();
        ed::encode_stop(bytes);
        if (!exchange(bytes, ed::Command::stop, reply)) break;
        note(reply);
      }
      std::unique_lock lock(mutex_);
      changed_.wait_for(lock, std::chrono::milliseconds(5), [&] { return quit_ || !blank_; });
      continue;
    }
    if (state == ed::PlaybackState::idle) {
      bytes.clear();
      ed::encode_prepare(bytes);
      if (!exchange(bytes, ed::Command::prepare, reply)) break;
      note(reply);
      if (reply.response != ed::Response::ack) {
        if (state == ed::PlaybackState::idle) {
          fail("the DAC refused to prepare ('" + std::string(1, static_cast<char>(reply.response)) +
               "')");
          break;
        }
        continue;
      }
      mark_next = false;  // a prepare empties the DAC's rate queue
      const std::lock_guard lock(mutex_);
      if (prepared_once) ++counts_.restarts;
      prepared_once = true;
      // What was sent and not played is gone with the DAC's buffer: the field starts again.
      played_base_ = counts_.points_played;
      sent_ = played_base_;
      while (!passes_.empty() && passes_.back().second > sent_) passes_.pop_back();
      cursor_ = 0;
      first_pass_sent_ = false;
      continue;
    }
    // A point rate asked for: queued at the DAC, then taken from the next point sent on.
    std::uint32_t wanted = 0;
    {
      const std::lock_guard lock(mutex_);
      wanted = wanted_rate_;
    }
    if (wanted != 0 && wanted != begin_rate && !mark_next && state == ed::PlaybackState::playing) {
      bytes.clear();
      ed::encode_queue_rate(bytes, wanted);
      if (!exchange(bytes, ed::Command::queue_rate, reply)) break;
      note(reply);
      const std::lock_guard lock(mutex_);
      if (reply.response == ed::Response::ack) {
        mark_next = true, queued_rate = wanted;
      } else {
        ++counts_.rates_refused;  // beyond the DAC's rates: the stream stays at its own
        wanted_rate_ = begin_rate;
      }
      continue;
    }
    if (reply.status.point_rate > 0) playing_rate = reply.status.point_rate;
    const double since = std::chrono::duration<double>(Clock::now() - reply_at).count();
    const double drained = state == ed::PlaybackState::playing ? since * playing_rate : 0.0;
    const std::size_t now_full =
        static_cast<std::size_t>(std::max(0.0, static_cast<double>(fullness) - drained));
    if (now_full + refill <= target) {
      const std::size_t n = std::min({target - now_full, chunk, current_->points.size() - cursor_});
      bytes.clear();
      ed::encode_data(bytes, std::span(current_->points).subspan(cursor_, n));
      // The first point's control word (bytes 3 and 4, little-endian): bit 15 takes the rate.
      if (mark_next) bytes[ed::kDataHeaderBytes + 1] |= 0x80;
      if (!exchange(bytes, ed::Command::data, reply)) break;
      note(reply);
      if (reply.response == ed::Response::ack) {
        const std::lock_guard lock(mutex_);
        if (mark_next) mark_next = false, begin_rate = queued_rate, ++counts_.rate_changes;
        if (current_->id != acked_id_) ++stats_.acked, acked_id_ = current_->id;
        cursor_ += n;
        sent_ += n;
        counts_.points_sent += n;
        ++counts_.data_commands;
        if (cursor_ == current_->points.size()) {
          cursor_ = 0;
          if (!first_pass_sent_ && current_->id > drawn_through_) {
            passes_.emplace_back(current_->id, sent_);
          }
          first_pass_sent_ = true;
        }
      }
      if (state == ed::PlaybackState::prepared && fullness >= target / 2) {
        bytes.clear();
        ed::encode_begin(bytes, 0, begin_rate);
        if (!exchange(bytes, ed::Command::begin, reply)) break;
        note(reply);
      }
      continue;
    }
    // Full enough: wait until it has drained to the refill mark (a commit, blank or quit wakes
    // it sooner); ping a DAC not heard from for 100 ms, so its count of points played moves on.
    const double wait_s =
        (static_cast<double>(now_full + refill) - static_cast<double>(target)) / playing_rate;
    if (since > 0.1) {
      bytes.clear();
      ed::encode_ping(bytes);
      if (!exchange(bytes, ed::Command::ping, reply)) break;
      note(reply);
      const std::lock_guard lock(mutex_);
      ++counts_.pings;
      continue;
    }
    std::unique_lock lock(mutex_);
    changed_.wait_for(lock, std::chrono::duration<double>(std::clamp(wait_s, 0.0002, 0.005)),
                      [&] { return quit_ || blank_ != blank; });
  }
  // Leaving: the DAC stopped (the lasers off) unless the link failed, then the connection closed.
  bool stop_dac = false;
  {
    const std::lock_guard lock(mutex_);
    stop_dac = !failure_ && state != ed::PlaybackState::idle;
  }
  if (stop_dac) {
    bytes.clear();
    ed::encode_stop(bytes);
    if (exchange(bytes, ed::Command::stop, reply)) note(reply);
  }
  try {
    transport_->close();
  } catch (const protocol::TransportError&) {
  }
  changed_.notify_all();
}

}  // namespace caligo::host
