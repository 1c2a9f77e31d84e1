#include "caligo/host/helios_link.hpp"

#include <cmath>
#include <thread>

namespace caligo::host {

namespace hx = protocol::helios;
using Clock = std::chrono::steady_clock;

HeliosLink::HeliosLink(std::unique_ptr<protocol::HeliosUsb> dac,
                       const calligraphic::DacModel& model,
                       const calligraphic::CalligraphicProjector& projector)
    : dac_(std::move(dac)), name_(dac_->name()), converter_(model, projector) {
  if (model.points_per_field() > hx::kMaxPoints) {
    throw LinkError(name_ + ": the DAC model's field has " +
                    std::to_string(model.points_per_field()) +
                    " points (point_rate_pps / field_rate_hz); a Helios frame holds at most 4095");
  }
  const long rate = std::lround(model.point_rate_pps);
  if (rate < hx::kMinRate || rate > hx::kMaxRate) {
    throw LinkError(name_ + ": a Helios plays 7..65535 points/s, not " + std::to_string(rate));
  }
  rate_ = static_cast<std::uint16_t>(rate);
  counts_.point_rate = rate_;
}

HeliosLink::~HeliosLink() = default;

hx::Point to_helios(const calligraphic::DacPoint& p) {
  return {static_cast<std::uint16_t>((p.x + 32768) >> 4),
          static_cast<std::uint16_t>((p.y + 32768) >> 4),
          static_cast<std::uint8_t>(p.r >> 8),
          static_cast<std::uint8_t>(p.g >> 8),
          static_cast<std::uint8_t>(p.b >> 8),
          static_cast<std::uint8_t>(p.i >> 8)};
}

calligraphic::DacPoint from_helios(const hx::Point& p) {
  const auto pos = [](std::uint16_t v) { return static_cast<std::int16_t>((v << 4) + 8 - 32768); };
  const auto drive = [](std::uint8_t v) { return static_cast<std::uint16_t>(v * 257); };
  return {pos(p.x), pos(p.y), drive(p.r), drive(p.g), drive(p.b), drive(p.i)};
}

void HeliosLink::encode(std::span<const calligraphic::DacPoint> points, std::uint16_t point_rate,
                        std::vector<hx::Point>& pts, std::vector<std::uint8_t>& out) {
  pts.resize(points.size());
  for (std::size_t k = 0; k < points.size(); ++k) pts[k] = to_helios(points[k]);
  // The maker's SDK: the DAC's microcontroller does not take transfers of 45 + 64 k points; such
  // a field goes one park point shorter (its last, blanked).
  if (pts.size() >= 45 && (pts.size() - 45) % 64 == 0) pts.pop_back();
  out.clear();
  hx::encode_frame(out, pts, point_rate);
}

void HeliosLink::fail(const std::string& why) {
  if (!failure_) failure_ = why;
  if (dac_) dac_->close();
}

std::uint32_t HeliosLink::commit(std::span<const protocol::WirePoint> points) {
  const calligraphic::DacFieldReport rep = converter_.convert(points, scratch_);
  const std::uint32_t id = ++newest_;
  ++stats_.committed;
  counts_.field_points = scratch_.size();
  counts_.lights_cut = rep.cut;
  if (std::abs(rep.worst_energy_error) > std::abs(counts_.worst_energy_error)) {
    counts_.worst_energy_error = rep.worst_energy_error;
  }
  if (failure_) return id;
  if (pending_id_ != 0) ++stats_.lost;  // replaced before it was written
  encode(scratch_, rate_, helios_points_, pending_);
  pending_id_ = id;
  step();
  return id;
}

bool HeliosLink::step() {
  if (failure_) return false;
  try {
    const hx::ControlAnswer a = dac_->ask(hx::Control::status);
    ++counts_.status_polls;
    ++stats_.status_requests;
    if (!a.ready) {
      ++counts_.busy_polls;
      return true;
    }
    // Ready: what was written before has left the buffer for the beam.
    if (written_id_ > drawn_through_) {
      drawn_through_ = written_id_;
      ++stats_.drawn;
    }
    if (pending_id_ != 0 && !blanked_) {
      dac_->send_frame(pending_);
      ++counts_.frames_sent;
      ++stats_.acked;
      written_id_ = pending_id_;
      pending_id_ = 0;
      last_.swap(pending_);
    }
    return true;
  } catch (const protocol::TransportError& e) {
    fail(e.what());
  } catch (const hx::ParseError& e) {
    fail(std::string("bad answer from the DAC: ") + e.what());
  }
  return false;
}

void HeliosLink::poll(std::chrono::milliseconds timeout) {
  const auto until = Clock::now() + timeout;
  do {
    if (!step()) return;
    if (timeout.count() > 0) std::this_thread::sleep_for(std::chrono::microseconds(500));
  } while (Clock::now() < until);
}

bool HeliosLink::wait_drawn(std::uint32_t id, std::chrono::milliseconds limit) {
  const auto until = Clock::now() + limit;
  while (drawn_through_ < id && !failure_ && Clock::now() < until) {
    if (!step()) break;
    if (drawn_through_ < id) std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
  return drawn_through_ >= id;
}

void HeliosLink::set_parameter(protocol::Parameter parameter, std::int32_t value,
                               std::chrono::milliseconds limit) {
  (void)limit;
  if (parameter != protocol::Parameter::blank) {
    throw LinkError(name_ +
                    ": a Helios has no parameter but blank (the light steps are in each "
                    "field's energies)");
  }
  if (failure_) throw LinkError(name_ + ": " + *failure_);
  try {
    if (value != 0) {
      dac_->send_control(hx::Control::stop);
      blanked_ = true;
    } else if (blanked_) {
      blanked_ = false;
      if (pending_id_ == 0 && !last_.empty()) {
        pending_.swap(last_);
        pending_id_ = written_id_;
      }
      step();
    }
  } catch (const protocol::TransportError& e) {
    fail(e.what());
    throw LinkError(name_ + ": " + e.what());
  }
}

void HeliosLink::finish(std::chrono::milliseconds limit) {
  if (newest_ != 0) wait_drawn(newest_, limit);
  stats_.lost = stats_.committed - stats_.drawn;
  if (!failure_ && dac_) {
    try {
      dac_->send_control(hx::Control::stop);
    } catch (const protocol::TransportError& e) {
      failure_ = e.what();
    }
    dac_->close();
  }
}

std::vector<FieldLink::DeviceCount> HeliosLink::device_counts() const {
  const auto i = [](std::uint64_t v) { return static_cast<std::int64_t>(v); };
  return {{"dac_frames_sent", i(counts_.frames_sent)},
          {"dac_status_polls", i(counts_.status_polls)},
          {"dac_busy_polls", i(counts_.busy_polls)},
          {"dac_point_rate_pps", i(counts_.point_rate)},
          {"dac_field_points", i(counts_.field_points)},
          {"dac_lights_cut", i(counts_.lights_cut)},
          {"dac_worst_energy_error", counts_.worst_energy_error},
          {"dac_firmware_version", i(dac_ ? dac_->firmware_version() : 0)}};
}

}  // namespace caligo::host
