// CIGI 3.3 packets by the ICD's tables (SISO-STD-013-2014, Interface Control Document for the
// Common Image Generator Interface, Version 3.3): byte offsets and bit positions below are the
// ICD's, bit 0 the least significant bit of its byte.
#include "caligo/protocol/cigi.hpp"

#include <algorithm>
#include <bit>
#include <cstring>
#include <stdexcept>
#include <string>

namespace caligo::protocol::cigi {
namespace {

constexpr std::size_t kIgControlSize = 24;
constexpr std::size_t kEntityControlSize = 48;
constexpr std::size_t kComponentControlSize = 32;
constexpr std::size_t kShortComponentControlSize = 16;
constexpr std::size_t kRateControlSize = 32;
constexpr std::size_t kCelestialSphereSize = 16;
constexpr std::size_t kAtmosphereControlSize = 32;
constexpr std::size_t kEnvironmentalRegionSize = 48;
constexpr std::size_t kWeatherControlSize = 56;
constexpr std::size_t kViewControlSize = 32;
constexpr std::size_t kViewDefinitionSize = 32;
constexpr std::size_t kStartOfFrameSize = 24;
constexpr std::size_t kIgMessageMaxSize = 104;

// Multi-byte fields in the message's byte order. The packets' fields are all naturally aligned
// within the packet, and packets are multiples of 8 bytes, so the 32- and 64-bit words never
// straddle one another; each is swapped as a whole.
class Writer {
 public:
  Writer(std::vector<std::uint8_t>& out, ByteOrder order, std::size_t size)
      : out_(out), order_(order), base_(out.size()) {
    out_.resize(base_ + size, 0);
  }
  void u8(std::size_t at, std::uint8_t v) { out_[base_ + at] = v; }
  void i8(std::size_t at, std::int8_t v) { out_[base_ + at] = static_cast<std::uint8_t>(v); }
  void u16(std::size_t at, std::uint16_t v) { put(at, order_ == swapped() ? bswap(v) : v); }
  void u32(std::size_t at, std::uint32_t v) { put(at, order_ == swapped() ? bswap(v) : v); }
  void f32(std::size_t at, float v) { u32(at, std::bit_cast<std::uint32_t>(v)); }
  void f64(std::size_t at, double v) {
    const auto w = std::bit_cast<std::uint64_t>(v);
    put(at, order_ == swapped() ? bswap(w) : w);
  }

 private:
  static constexpr ByteOrder swapped() {
    return std::endian::native == std::endian::little ? ByteOrder::big : ByteOrder::little;
  }
  static std::uint16_t bswap(std::uint16_t v) { return __builtin_bswap16(v); }
  static std::uint32_t bswap(std::uint32_t v) { return __builtin_bswap32(v); }
  static std::uint64_t bswap(std::uint64_t v) { return __builtin_bswap64(v); }
  template <class T>
  void put(std::size_t at, T v) {
    std::memcpy(out_.data() + base_ + at, &v, sizeof v);
  }
  std::vector<std::uint8_t>& out_;
  ByteOrder order_;
  std::size_t base_;
};

class Reader {
 public:
  Reader(const std::uint8_t* p, ByteOrder order) : p_(p), swap_(order != native()) {}
  [[nodiscard]] std::uint8_t u8(std::size_t at) const { return p_[at]; }
  [[nodiscard]] std::int8_t i8(std::size_t at) const { return static_cast<std::int8_t>(p_[at]); }
  [[nodiscard]] bool bit(std::size_t at, int b) const { return ((p_[at] >> b) & 1U) != 0; }
  [[nodiscard]] std::uint8_t bits(std::size_t at, int lo, int count) const {
    return static_cast<std::uint8_t>((p_[at] >> lo) & ((1U << count) - 1U));
  }
  [[nodiscard]] std::uint16_t u16(std::size_t at) const {
    const auto v = get<std::uint16_t>(at);
    return swap_ ? __builtin_bswap16(v) : v;
  }
  [[nodiscard]] std::uint32_t u32(std::size_t at) const {
    const auto v = get<std::uint32_t>(at);
    return swap_ ? __builtin_bswap32(v) : v;
  }
  [[nodiscard]] float f32(std::size_t at) const { return std::bit_cast<float>(u32(at)); }
  [[nodiscard]] double f64(std::size_t at) const {
    const auto v = get<std::uint64_t>(at);
    return std::bit_cast<double>(swap_ ? __builtin_bswap64(v) : v);
  }

 private:
  static constexpr ByteOrder native() {
    return std::endian::native == std::endian::little ? ByteOrder::little : ByteOrder::big;
  }
  template <class T>
  [[nodiscard]] T get(std::size_t at) const {
    T v;
    std::memcpy(&v, p_ + at, sizeof v);
    return v;
  }
  const std::uint8_t* p_;
  bool swap_;
};

std::uint8_t flag(bool b, int bit) {
  return static_cast<std::uint8_t>(b ? 1U << bit : 0U);
}

// A field of `count` bits at `lo`, refused when it does not fit.
std::uint8_t field(unsigned v, int lo, int count, const char* name) {
  if (v >= (1U << count)) {
    throw std::invalid_argument(std::string("CIGI: ") + name + " " + std::to_string(v) +
                                " does not fit its " + std::to_string(count) + " bits");
  }
  return static_cast<std::uint8_t>(v << lo);
}

void header(Writer& w, PacketId id, std::size_t size) {
  w.u8(0, static_cast<std::uint8_t>(id));
  w.u8(1, static_cast<std::uint8_t>(size));
}

struct Encoder {
  std::vector<std::uint8_t>& out;
  ByteOrder order;

  void operator()(const IgControl& p) const {
    Writer w(out, order, kIgControlSize);
    header(w, PacketId::ig_control, kIgControlSize);
    w.u8(2, kMajorVersion);
    w.i8(3, p.database_number);
    w.u8(4, field(static_cast<unsigned>(p.ig_mode), 0, 2, "IG mode") | flag(p.timestamp_valid, 2) |
                flag(p.extrapolation_enable, 3) | field(p.minor_version, 4, 4, "minor version"));
    w.u16(6, kByteSwapMagic);
    w.u32(8, p.host_frame);
    w.u32(12, p.timestamp_10us);
    w.u32(16, p.last_ig_frame);
  }
  void operator()(const EntityControl& p) const {
    Writer w(out, order, kEntityControlSize);
    header(w, PacketId::entity_control, kEntityControlSize);
    w.u16(2, p.entity_id);
    w.u8(4, field(p.entity_state, 0, 2, "entity state") | flag(p.attach_state, 2) |
                flag(p.collision_detection, 3) | flag(p.inherit_alpha, 4) |
                field(p.ground_clamp, 5, 2, "ground/ocean clamp"));
    w.u8(5, flag(p.animation_direction, 0) | flag(p.animation_loop, 1) |
                field(p.animation_state, 2, 2, "animation state") |
                flag(p.extrapolation_enable, 4));
    w.u8(6, p.alpha);
    w.u16(8, p.entity_type);
    w.u16(10, p.parent_id);
    w.f32(12, p.roll_deg);
    w.f32(16, p.pitch_deg);
    w.f32(20, p.yaw_deg);
    w.f64(24, p.lat_deg);
    w.f64(32, p.lon_deg);
    w.f64(40, p.alt_m);
  }
  void operator()(const ComponentControl& p) const {
    Writer w(out, order, kComponentControlSize);
    header(w, PacketId::component_control, kComponentControlSize);
    w.u16(2, p.component_id);
    w.u16(4, p.instance_id);
    w.u8(6, field(p.component_class, 0, 6, "component class"));
    w.u8(7, p.component_state);
    for (std::size_t i = 0; i < p.data.size(); ++i) w.u32(8 + 4 * i, p.data[i]);
  }
  void operator()(const ShortComponentControl& p) const {
    Writer w(out, order, kShortComponentControlSize);
    header(w, PacketId::short_component_control, kShortComponentControlSize);
    w.u16(2, p.component_id);
    w.u16(4, p.instance_id);
    w.u8(6, field(p.component_class, 0, 6, "component class"));
    w.u8(7, p.component_state);
    w.u32(8, p.data[0]);
    w.u32(12, p.data[1]);
  }
  void operator()(const RateControl& p) const {
    Writer w(out, order, kRateControlSize);
    header(w, PacketId::rate_control, kRateControlSize);
    w.u16(2, p.entity_id);
    w.u8(4, p.articulated_part_id);
    w.u8(5, flag(p.apply_to_articulated_part, 0) | flag(p.coordinate_system, 1));
    w.f32(8, p.x_m_s);
    w.f32(12, p.y_m_s);
    w.f32(16, p.z_m_s);
    w.f32(20, p.roll_deg_s);
    w.f32(24, p.pitch_deg_s);
    w.f32(28, p.yaw_deg_s);
  }
  void operator()(const CelestialSphereControl& p) const {
    Writer w(out, order, kCelestialSphereSize);
    header(w, PacketId::celestial_sphere_control, kCelestialSphereSize);
    w.u8(2, p.hour);
    w.u8(3, p.minute);
    w.u8(4, flag(p.ephemeris_enable, 0) | flag(p.sun_enable, 1) | flag(p.moon_enable, 2) |
                flag(p.star_enable, 3) | flag(p.date_time_valid, 4));
    w.u32(8, p.date_mmddyyyy);
    w.f32(12, p.star_intensity_pct);
  }
  void operator()(const AtmosphereControl& p) const {
    Writer w(out, order, kAtmosphereControlSize);
    header(w, PacketId::atmosphere_control, kAtmosphereControlSize);
    w.u8(2, flag(p.atmospheric_model_enable, 0));
    w.u8(3, p.humidity_pct);
    w.f32(4, p.air_temperature_c);
    w.f32(8, p.visibility_m);
    w.f32(12, p.horizontal_wind_m_s);
    w.f32(16, p.vertical_wind_m_s);
    w.f32(20, p.wind_direction_deg);
    w.f32(24, p.barometric_pressure_hpa);
  }
  void operator()(const EnvironmentalRegionControl& p) const {
    Writer w(out, order, kEnvironmentalRegionSize);
    header(w, PacketId::environmental_region_control, kEnvironmentalRegionSize);
    w.u16(2, p.region_id);
    w.u8(4, field(p.region_state, 0, 2, "region state") | flag(p.merge_weather, 2) |
                flag(p.merge_aerosol, 3) | flag(p.merge_maritime, 4) |
                flag(p.merge_terrestrial, 5));
    w.f64(8, p.lat_deg);
    w.f64(16, p.lon_deg);
    w.f32(24, p.size_x_m);
    w.f32(28, p.size_y_m);
    w.f32(32, p.corner_radius_m);
    w.f32(36, p.rotation_deg);
    w.f32(40, p.transition_perimeter_m);
  }
  void operator()(const WeatherControl& p) const {
    Writer w(out, order, kWeatherControlSize);
    header(w, PacketId::weather_control, kWeatherControlSize);
    w.u16(2, p.entity_region_id);
    w.u8(4, p.layer_id);
    w.u8(5, p.humidity_pct);
    w.u8(6, flag(p.weather_enable, 0) | flag(p.scud_enable, 1) | flag(p.random_winds, 2) |
                flag(p.random_lightning, 3) | field(p.cloud_type, 4, 4, "cloud type"));
    w.u8(7, field(p.scope, 0, 2, "scope") | field(p.severity, 2, 3, "severity"));
    w.f32(8, p.air_temperature_c);
    w.f32(12, p.visibility_m);
    w.f32(16, p.scud_frequency_pct);
    w.f32(20, p.coverage_pct);
    w.f32(24, p.base_elevation_m);
    w.f32(28, p.thickness_m);
    w.f32(32, p.transition_band_m);
    w.f32(36, p.horizontal_wind_m_s);
    w.f32(40, p.vertical_wind_m_s);
    w.f32(44, p.wind_direction_deg);
    w.f32(48, p.barometric_pressure_hpa);
    w.f32(52, p.aerosol_g_m3);
  }
  void operator()(const ViewControl& p) const {
    Writer w(out, order, kViewControlSize);
    header(w, PacketId::view_control, kViewControlSize);
    w.u16(2, p.view_id);
    w.u8(4, p.group_id);
    w.u8(5, flag(p.x_enable, 0) | flag(p.y_enable, 1) | flag(p.z_enable, 2) |
                flag(p.roll_enable, 3) | flag(p.pitch_enable, 4) | flag(p.yaw_enable, 5));
    w.u16(6, p.entity_id);
    w.f32(8, p.x_m);
    w.f32(12, p.y_m);
    w.f32(16, p.z_m);
    w.f32(20, p.roll_deg);
    w.f32(24, p.pitch_deg);
    w.f32(28, p.yaw_deg);
  }
  void operator()(const ViewDefinition& p) const {
    Writer w(out, order, kViewDefinitionSize);
    header(w, PacketId::view_definition, kViewDefinitionSize);
    w.u16(2, p.view_id);
    w.u8(4, p.group_id);
    w.u8(5, flag(p.near_enable, 0) | flag(p.far_enable, 1) | flag(p.left_enable, 2) |
                flag(p.right_enable, 3) | flag(p.top_enable, 4) | flag(p.bottom_enable, 5) |
                field(p.mirror_mode, 6, 2, "mirror mode"));
    w.u8(6, field(p.pixel_replication, 0, 3, "pixel replication") |
                flag(p.projection_orthographic, 3) | flag(p.reorder, 4) |
                field(p.view_type, 5, 3, "view type"));
    w.f32(8, p.near_m);
    w.f32(12, p.far_m);
    w.f32(16, p.left_deg);
    w.f32(20, p.right_deg);
    w.f32(24, p.top_deg);
    w.f32(28, p.bottom_deg);
  }
  void operator()(const StartOfFrame& p) const {
    Writer w(out, order, kStartOfFrameSize);
    header(w, PacketId::start_of_frame, kStartOfFrameSize);
    w.u8(2, kMajorVersion);
    w.i8(3, p.database_number);
    w.u8(4, p.ig_status);
    w.u8(5, field(static_cast<unsigned>(p.ig_mode), 0, 2, "IG mode") | flag(p.timestamp_valid, 2) |
                flag(p.earth_reference_model_host_defined, 3) |
                field(p.minor_version, 4, 4, "minor version"));
    w.u16(6, kByteSwapMagic);
    w.u32(8, p.ig_frame);
    w.u32(12, p.timestamp_10us);
    w.u32(16, p.last_host_frame);
  }
  void operator()(const IgMessage& p) const {
    const std::size_t size = size_of(Packet(p));
    Writer w(out, order, size);
    header(w, PacketId::ig_message, size);
    w.u16(2, p.message_id);
    const std::string_view text = p.view();
    std::memcpy(out.data() + out.size() - size + 4, text.data(), text.size());
  }
};

// Decoding of one packet whose size has been checked, in place into `slot` (a datagram's
// packets are written once, not copied); false for a field out of range.
bool read_packet(PacketId id, const Reader& r, std::size_t size, Packet& slot) {
  switch (id) {
    case PacketId::ig_control: {
      auto& p = slot.emplace<IgControl>();
      p.database_number = r.i8(3);
      p.ig_mode = static_cast<IgMode>(r.bits(4, 0, 2));
      p.timestamp_valid = r.bit(4, 2);
      p.extrapolation_enable = r.bit(4, 3);
      p.minor_version = r.bits(4, 4, 4);
      p.host_frame = r.u32(8);
      p.timestamp_10us = r.u32(12);
      p.last_ig_frame = r.u32(16);
      return true;
    }
    case PacketId::start_of_frame: {
      auto& p = slot.emplace<StartOfFrame>();
      p.database_number = r.i8(3);
      p.ig_status = r.u8(4);
      p.ig_mode = static_cast<IgMode>(r.bits(5, 0, 2));
      p.timestamp_valid = r.bit(5, 2);
      p.earth_reference_model_host_defined = r.bit(5, 3);
      p.minor_version = r.bits(5, 4, 4);
      p.ig_frame = r.u32(8);
      p.timestamp_10us = r.u32(12);
      p.last_host_frame = r.u32(16);
      return true;
    }
    case PacketId::entity_control: {
      auto& p = slot.emplace<EntityControl>();
      p.entity_id = r.u16(2);
      p.entity_state = r.bits(4, 0, 2);
      p.attach_state = r.bit(4, 2);
      p.collision_detection = r.bit(4, 3);
      p.inherit_alpha = r.bit(4, 4);
      p.ground_clamp = r.bits(4, 5, 2);
      p.animation_direction = r.bit(5, 0);
      p.animation_loop = r.bit(5, 1);
      p.animation_state = r.bits(5, 2, 2);
      p.extrapolation_enable = r.bit(5, 4);
      p.alpha = r.u8(6);
      p.entity_type = r.u16(8);
      p.parent_id = r.u16(10);
      p.roll_deg = r.f32(12);
      p.pitch_deg = r.f32(16);
      p.yaw_deg = r.f32(20);
      p.lat_deg = r.f64(24);
      p.lon_deg = r.f64(32);
      p.alt_m = r.f64(40);
      if (p.entity_state > 2 || p.ground_clamp > 2) return false;
      return true;
    }
    case PacketId::component_control: {
      auto& p = slot.emplace<ComponentControl>();
      p.component_id = r.u16(2);
      p.instance_id = r.u16(4);
      p.component_class = r.bits(6, 0, 6);
      p.component_state = r.u8(7);
      for (std::size_t i = 0; i < p.data.size(); ++i) p.data[i] = r.u32(8 + 4 * i);
      return true;
    }
    case PacketId::short_component_control: {
      auto& p = slot.emplace<ShortComponentControl>();
      p.component_id = r.u16(2);
      p.instance_id = r.u16(4);
      p.component_class = r.bits(6, 0, 6);
      p.component_state = r.u8(7);
      p.data = {r.u32(8), r.u32(12)};
      return true;
    }
    case PacketId::rate_control: {
      auto& p = slot.emplace<RateControl>();
      p.entity_id = r.u16(2);
      p.articulated_part_id = r.u8(4);
      p.apply_to_articulated_part = r.bit(5, 0);
      p.coordinate_system = r.bit(5, 1);
      p.x_m_s = r.f32(8);
      p.y_m_s = r.f32(12);
      p.z_m_s = r.f32(16);
      p.roll_deg_s = r.f32(20);
      p.pitch_deg_s = r.f32(24);
      p.yaw_deg_s = r.f32(28);
      return true;
    }
    case PacketId::celestial_sphere_control: {
      auto& p = slot.emplace<CelestialSphereControl>();
      p.hour = r.u8(2);
      p.minute = r.u8(3);
      p.ephemeris_enable = r.bit(4, 0);
      p.sun_enable = r.bit(4, 1);
      p.moon_enable = r.bit(4, 2);
      p.star_enable = r.bit(4, 3);
      p.date_time_valid = r.bit(4, 4);
      p.date_mmddyyyy = r.u32(8);
      p.star_intensity_pct = r.f32(12);
      if (p.hour > 23 || p.minute > 59) return false;
      return true;
    }
    case PacketId::atmosphere_control: {
      auto& p = slot.emplace<AtmosphereControl>();
      p.atmospheric_model_enable = r.bit(2, 0);
      p.humidity_pct = r.u8(3);
      p.air_temperature_c = r.f32(4);
      p.visibility_m = r.f32(8);
      p.horizontal_wind_m_s = r.f32(12);
      p.vertical_wind_m_s = r.f32(16);
      p.wind_direction_deg = r.f32(20);
      p.barometric_pressure_hpa = r.f32(24);
      return true;
    }
    case PacketId::environmental_region_control: {
      auto& p = slot.emplace<EnvironmentalRegionControl>();
      p.region_id = r.u16(2);
      p.region_state = r.bits(4, 0, 2);
      p.merge_weather = r.bit(4, 2);
      p.merge_aerosol = r.bit(4, 3);
      p.merge_maritime = r.bit(4, 4);
      p.merge_terrestrial = r.bit(4, 5);
      p.lat_deg = r.f64(8);
      p.lon_deg = r.f64(16);
      p.size_x_m = r.f32(24);
      p.size_y_m = r.f32(28);
      p.corner_radius_m = r.f32(32);
      p.rotation_deg = r.f32(36);
      p.transition_perimeter_m = r.f32(40);
      if (p.region_state > 2) return false;
      return true;
    }
    case PacketId::weather_control: {
      auto& p = slot.emplace<WeatherControl>();
      p.entity_region_id = r.u16(2);
      p.layer_id = r.u8(4);
      p.humidity_pct = r.u8(5);
      p.weather_enable = r.bit(6, 0);
      p.scud_enable = r.bit(6, 1);
      p.random_winds = r.bit(6, 2);
      p.random_lightning = r.bit(6, 3);
      p.cloud_type = r.bits(6, 4, 4);
      p.scope = r.bits(7, 0, 2);
      p.severity = r.bits(7, 2, 3);
      p.air_temperature_c = r.f32(8);
      p.visibility_m = r.f32(12);
      p.scud_frequency_pct = r.f32(16);
      p.coverage_pct = r.f32(20);
      p.base_elevation_m = r.f32(24);
      p.thickness_m = r.f32(28);
      p.transition_band_m = r.f32(32);
      p.horizontal_wind_m_s = r.f32(36);
      p.vertical_wind_m_s = r.f32(40);
      p.wind_direction_deg = r.f32(44);
      p.barometric_pressure_hpa = r.f32(48);
      p.aerosol_g_m3 = r.f32(52);
      if (p.scope > 2 || p.severity > 5) return false;
      return true;
    }
    case PacketId::view_control: {
      auto& p = slot.emplace<ViewControl>();
      p.view_id = r.u16(2);
      p.group_id = r.u8(4);
      p.x_enable = r.bit(5, 0);
      p.y_enable = r.bit(5, 1);
      p.z_enable = r.bit(5, 2);
      p.roll_enable = r.bit(5, 3);
      p.pitch_enable = r.bit(5, 4);
      p.yaw_enable = r.bit(5, 5);
      p.entity_id = r.u16(6);
      p.x_m = r.f32(8);
      p.y_m = r.f32(12);
      p.z_m = r.f32(16);
      p.roll_deg = r.f32(20);
      p.pitch_deg = r.f32(24);
      p.yaw_deg = r.f32(28);
      return true;
    }
    case PacketId::view_definition: {
      auto& p = slot.emplace<ViewDefinition>();
      p.view_id = r.u16(2);
      p.group_id = r.u8(4);
      p.near_enable = r.bit(5, 0);
      p.far_enable = r.bit(5, 1);
      p.left_enable = r.bit(5, 2);
      p.right_enable = r.bit(5, 3);
      p.top_enable = r.bit(5, 4);
      p.bottom_enable = r.bit(5, 5);
      p.mirror_mode = r.bits(5, 6, 2);
      p.pixel_replication = r.bits(6, 0, 3);
      p.projection_orthographic = r.bit(6, 3);
      p.reorder = r.bit(6, 4);
      p.view_type = r.bits(6, 5, 3);
      p.near_m = r.f32(8);
      p.far_m = r.f32(12);
      p.left_deg = r.f32(16);
      p.right_deg = r.f32(20);
      p.top_deg = r.f32(24);
      p.bottom_deg = r.f32(28);
      return true;
    }
    case PacketId::ig_message: {
      auto& p = slot.emplace<IgMessage>();
      p.message_id = r.u16(2);
      // The text runs from byte 4 to its NUL, which must lie inside the packet.
      std::size_t n = 0;
      while (4 + n < size && r.u8(4 + n) != 0) ++n;
      if (4 + n == size || n > IgMessage::kMaxText) return false;
      for (std::size_t i = 0; i < n; ++i) p.text[i] = static_cast<char>(r.u8(4 + i));
      return true;
    }
  }
  return false;
}

bool known(std::uint8_t id) {
  switch (static_cast<PacketId>(id)) {
    case PacketId::ig_control:
    case PacketId::entity_control:
    case PacketId::component_control:
    case PacketId::short_component_control:
    case PacketId::rate_control:
    case PacketId::celestial_sphere_control:
    case PacketId::atmosphere_control:
    case PacketId::environmental_region_control:
    case PacketId::weather_control:
    case PacketId::view_control:
    case PacketId::view_definition:
    case PacketId::start_of_frame:
    case PacketId::ig_message:
      return true;
  }
  return false;
}

}  // namespace

std::string_view IgMessage::view() const {
  return {text.data(),
          static_cast<std::size_t>(std::find(text.begin(), text.end() - 1, '\0') - text.begin())};
}

void IgMessage::set(std::string_view s) {
  text.fill('\0');
  const std::size_t n = std::min(s.size(), kMaxText);
  std::copy_n(s.begin(), n, text.begin());
  // A NUL inside `s` ends the text, as it would on the wire.
}

PacketId id_of(const Packet& p) {
  static constexpr PacketId kIds[] = {
      PacketId::ig_control,         PacketId::entity_control,
      PacketId::component_control,  PacketId::short_component_control,
      PacketId::rate_control,       PacketId::celestial_sphere_control,
      PacketId::atmosphere_control, PacketId::environmental_region_control,
      PacketId::weather_control,    PacketId::view_control,
      PacketId::view_definition,    PacketId::start_of_frame,
      PacketId::ig_message};
  static_assert(std::size(kIds) == std::variant_size_v<Packet>);
  return kIds[p.index()];
}

std::string_view to_string(PacketId id) {
  switch (id) {
    case PacketId::ig_control:
      return "IG Control";
    case PacketId::entity_control:
      return "Entity Control";
    case PacketId::component_control:
      return "Component Control";
    case PacketId::short_component_control:
      return "Short Component Control";
    case PacketId::rate_control:
      return "Rate Control";
    case PacketId::celestial_sphere_control:
      return "Celestial Sphere Control";
    case PacketId::atmosphere_control:
      return "Atmosphere Control";
    case PacketId::environmental_region_control:
      return "Environmental Region Control";
    case PacketId::weather_control:
      return "Weather Control";
    case PacketId::view_control:
      return "View Control";
    case PacketId::view_definition:
      return "View Definition";
    case PacketId::start_of_frame:
      return "Start of Frame";
    case PacketId::ig_message:
      return "IG Message";
  }
  return "unknown";
}

std::size_t fixed_size(std::uint8_t id) {
  switch (static_cast<PacketId>(id)) {
    case PacketId::ig_control:
      return kIgControlSize;
    case PacketId::entity_control:
      return kEntityControlSize;
    case PacketId::component_control:
      return kComponentControlSize;
    case PacketId::short_component_control:
      return kShortComponentControlSize;
    case PacketId::rate_control:
      return kRateControlSize;
    case PacketId::celestial_sphere_control:
      return kCelestialSphereSize;
    case PacketId::atmosphere_control:
      return kAtmosphereControlSize;
    case PacketId::environmental_region_control:
      return kEnvironmentalRegionSize;
    case PacketId::weather_control:
      return kWeatherControlSize;
    case PacketId::view_control:
      return kViewControlSize;
    case PacketId::view_definition:
      return kViewDefinitionSize;
    case PacketId::start_of_frame:
      return kStartOfFrameSize;
    case PacketId::ig_message:
      return 0;
  }
  return 0;
}

std::size_t size_of(const Packet& p) {
  if (const auto* m = std::get_if<IgMessage>(&p)) {
    // Id, size, message id, the text and its NUL, rounded up to 8 bytes.
    return (4 + m->view().size() + 1 + 7) / 8 * 8;
  }
  return fixed_size(static_cast<std::uint8_t>(id_of(p)));
}

void append(std::vector<std::uint8_t>& out, const Packet& p, ByteOrder order) {
  std::visit(Encoder{out, order}, p);
}

std::vector<std::uint8_t> encode(std::span<const Packet> packets, ByteOrder order) {
  std::vector<std::uint8_t> out;
  for (const Packet& p : packets) append(out, p, order);
  return out;
}

std::string_view to_string(DecodeError e) {
  switch (e) {
    case DecodeError::too_short:
      return "shorter than its leading packet";
    case DecodeError::no_leading_control:
      return "does not start with IG Control or Start of Frame";
    case DecodeError::bad_byte_swap_magic:
      return "byte-swap magic is neither 0x8000 nor 0x0080";
    case DecodeError::wrong_major_version:
      return "CIGI major version is not 3";
    case DecodeError::wrong_minor_version:
      return "CIGI minor version is not 3 (3.3 layouts)";
    case DecodeError::truncated_packet:
      return "a packet runs past the datagram's end";
    case DecodeError::bad_packet_size:
      return "a packet's size does not match its id";
    case DecodeError::bad_field:
      return "a packet field is out of its range";
    case DecodeError::more_than_one_control:
      return "a second IG Control or Start of Frame in one datagram";
  }
  return "unknown";
}

DecodeResult decode(std::span<const std::uint8_t> datagram, DecodedMessage& out) {
  out.clear();
  const auto fail = [](DecodeError e, std::size_t at) { return DecodeResult{false, e, at}; };
  // The leading packet: its id, version and byte order.
  if (datagram.size() < 2) return fail(DecodeError::too_short, 0);
  const std::uint8_t lead = datagram[0];
  if (lead != static_cast<std::uint8_t>(PacketId::ig_control) &&
      lead != static_cast<std::uint8_t>(PacketId::start_of_frame)) {
    return fail(DecodeError::no_leading_control, 0);
  }
  if (datagram.size() < kIgControlSize) return fail(DecodeError::too_short, 0);
  if (datagram[1] != kIgControlSize) return fail(DecodeError::bad_packet_size, 1);
  if (datagram[2] != kMajorVersion) return fail(DecodeError::wrong_major_version, 2);
  if (datagram[6] == 0x80 && datagram[7] == 0x00) {
    out.order = ByteOrder::big;
  } else if (datagram[6] == 0x00 && datagram[7] == 0x80) {
    out.order = ByteOrder::little;
  } else {
    return fail(DecodeError::bad_byte_swap_magic, 6);
  }
  // The minor version: IG Control's byte 4, Start of Frame's byte 5 (upper nibbles).
  const std::size_t minor_at = lead == static_cast<std::uint8_t>(PacketId::ig_control) ? 4 : 5;
  if ((datagram[minor_at] >> 4) != kMinorVersion) {
    return fail(DecodeError::wrong_minor_version, minor_at);
  }

  std::size_t at = 0;
  while (at < datagram.size()) {
    if (datagram.size() - at < 2) return fail(DecodeError::truncated_packet, at);
    const std::uint8_t id = datagram[at];
    const std::size_t size = datagram[at + 1];
    if (size == 0 || size % 8 != 0) return fail(DecodeError::bad_packet_size, at + 1);
    if (size > datagram.size() - at) return fail(DecodeError::truncated_packet, at);
    if (!known(id)) {
      ++out.skipped;
      at += size;
      continue;
    }
    const std::size_t want = fixed_size(id);
    if (want != 0 ? size != want : size > kIgMessageMaxSize) {
      return fail(DecodeError::bad_packet_size, at + 1);
    }
    if (at != 0 && (id == static_cast<std::uint8_t>(PacketId::ig_control) ||
                    id == static_cast<std::uint8_t>(PacketId::start_of_frame))) {
      return fail(DecodeError::more_than_one_control, at);
    }
    Packet p;
    if (!read_packet(static_cast<PacketId>(id), Reader(datagram.data() + at, out.order), size, p)) {
      return fail(DecodeError::bad_field, at);
    }
    out.packets.push_back(p);
    at += size;
  }
  return {true, DecodeError::too_short, datagram.size()};
}

}  // namespace caligo::protocol::cigi
