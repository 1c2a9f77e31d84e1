#include "caligo/firmware/helios_dac.hpp"

namespace caligo::firmware {

namespace hx = protocol::helios;

HeliosDac::HeliosDac(std::string name, std::uint32_t firmware_version)
    : name_(std::move(name)), firmware_(firmware_version) {}

void HeliosDac::frame(std::span<const std::uint8_t> bytes) {
  hx::Frame f;
  try {
    f = hx::decode_frame(bytes);
  } catch (const hx::ParseError&) {
    ++counters_.bad_frames;
    return;
  }
  if (buffered_) {
    ++counters_.frames_refused;
    return;
  }
  ++counters_.frames_received;
  counters_.points_received += f.points.size();
  if (observer_ != nullptr) {
    for (const hx::Point& p : f.points) observer_(observer_context_, p);
  }
  shutter_ = true;
  if (playing_.points.empty() || (f.flags & hx::kFlagStartImmediately) != 0) {
    playing_ = std::move(f);
    position_ = 0;
    last_rate_ = playing_.point_rate;
    if (playing_.points.empty()) clock_s_ = 0.0;
  } else {
    buffered_ = std::move(f);
  }
}

void HeliosDac::end_of_pass() {
  position_ = 0;
  if (buffered_) {
    playing_ = std::move(*buffered_);
    buffered_.reset();
    last_rate_ = playing_.point_rate;
  } else if ((playing_.flags & hx::kFlagSingleMode) != 0) {
    playing_ = {};
    clock_s_ = 0.0;
  }
}

std::optional<std::vector<std::uint8_t>> HeliosDac::control(std::span<const std::uint8_t> bytes) {
  if (bytes.empty()) {
    ++counters_.bad_controls;
    return std::nullopt;
  }
  const std::uint8_t value = bytes.size() > 1 ? bytes[1] : 0;
  std::vector<std::uint8_t> out;
  switch (bytes[0]) {
    case static_cast<std::uint8_t>(hx::Control::stop):
      ++counters_.stops;
      playing_ = {};
      buffered_.reset();
      position_ = 0;
      clock_s_ = 0.0;
      shutter_ = false;
      return std::nullopt;
    case static_cast<std::uint8_t>(hx::Control::shutter):
      shutter_ = value != 0;
      return std::nullopt;
    case static_cast<std::uint8_t>(hx::Control::status):
      ++counters_.status_polls;
      hx::encode_answer(out, {hx::Control::status, ready(), 0, {}});
      return out;
    case static_cast<std::uint8_t>(hx::Control::firmware_version):
      hx::encode_answer(out, {hx::Control::firmware_version, false, firmware_, {}});
      return out;
    case static_cast<std::uint8_t>(hx::Control::name):
      hx::encode_answer(out, {hx::Control::name, false, 0, name_});
      return out;
    case static_cast<std::uint8_t>(hx::Control::sdk_version):
      return std::nullopt;
    default:
      ++counters_.bad_controls;
      return std::nullopt;
  }
}

}  // namespace caligo::firmware
