// CIGI 3.3 packets by the ICD's tables (SISO-STD-013-2014, Interface Control Document for the
// Common Image Generator Interface, Version 3.3): byte offsets and bit positions below are the
// ICD's, bit 0 the least significant bit of its byte.
#include "caligo/protocol/cigi.hpp"

#include <algorithm>
#include <bit>
#include <cstring>
#include <iterator>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

namespace caligo::protocol::cigi {
namespace {

// Multi-byte fields in the message's byte order. The packets' fields are all naturally aligned
// within the packet, and packets are multiples of 8 bytes, so the 32- and 64-bit words never
// straddle one another; each is swapped as a whole.
constexpr ByteOrder native_order() {
  return std::endian::native == std::endian::little ? ByteOrder::little : ByteOrder::big;
}
inline std::uint16_t bswap(std::uint16_t v) {
  return __builtin_bswap16(v);
}
inline std::uint32_t bswap(std::uint32_t v) {
  return __builtin_bswap32(v);
}
inline std::uint64_t bswap(std::uint64_t v) {
  return __builtin_bswap64(v);
}

// Each packet's layout is written once, as a walk over its fields (`describe` below), and walked
// by two visitors: PacketWriter puts the fields into bytes, PacketReader takes them out. A field
// is named by its ICD byte offset, bit position and width; `max` is the largest value the ICD
// defines (the reader refuses a larger one; the writer refuses only what does not fit its bits).
class PacketWriter {
 public:
  static constexpr bool kWrites = true;
  PacketWriter(std::vector<std::uint8_t>& out, ByteOrder order, PacketId id, std::size_t size)
      : out_(out), swap_(order != native_order()), base_(out.size()) {
    out_.resize(base_ + size, 0);
    out_[base_] = static_cast<std::uint8_t>(id);
    out_[base_ + 1] = static_cast<std::uint8_t>(size);
  }
  void u8(std::size_t at, std::uint8_t v, unsigned /*max*/ = 255) { out_[base_ + at] = v; }
  void i8(std::size_t at, std::int8_t v) { out_[base_ + at] = static_cast<std::uint8_t>(v); }
  void u16(std::size_t at, std::uint16_t v) { put(at, swap_ ? bswap(v) : v); }
  void u32(std::size_t at, std::uint32_t v) { put(at, swap_ ? bswap(v) : v); }
  void f32(std::size_t at, float v) { u32(at, std::bit_cast<std::uint32_t>(v)); }
  void f64(std::size_t at, double v) {
    const auto w = std::bit_cast<std::uint64_t>(v);
    put(at, swap_ ? bswap(w) : w);
  }
  template <std::size_t N>
  void u32s(std::size_t at, const std::array<std::uint32_t, N>& v) {
    for (std::size_t i = 0; i < N; ++i) u32(at + 4 * i, v[i]);
  }
  void flag(std::size_t at, int bit, bool v) {
    out_[base_ + at] |= static_cast<std::uint8_t>(v ? 1U << bit : 0U);
  }
  // A field of `count` bits at `lo`, refused when it does not fit.
  template <class T>
  void bits(std::size_t at, int lo, int count, T v, const char* name, unsigned /*max*/ = 255) {
    const auto u = static_cast<unsigned>(v);
    if (u >= (1U << count)) {
      throw std::invalid_argument(std::string("CIGI: ") + name + " " + std::to_string(u) +
                                  " does not fit its " + std::to_string(count) + " bits");
    }
    out_[base_ + at] |= static_cast<std::uint8_t>(u << lo);
  }
  void major_version(std::size_t at) { out_[base_ + at] = kMajorVersion; }
  void byte_swap_magic(std::size_t at) { u16(at, kByteSwapMagic); }
  // IG Message's text and its NUL (the packet's size leaves room for both).
  void text(std::size_t at, const IgMessage& m) {
    const std::string_view t = m.view();
    std::memcpy(out_.data() + base_ + at, t.data(), t.size());
  }

 private:
  template <class T>
  void put(std::size_t at, T v) {
    std::memcpy(out_.data() + base_ + at, &v, sizeof v);
  }
  std::vector<std::uint8_t>& out_;
  bool swap_;
  std::size_t base_;
};

// Reads one packet whose size has been checked; ok() false for a field out of its range.
class PacketReader {
 public:
  static constexpr bool kWrites = false;
  PacketReader(const std::uint8_t* p, std::size_t size, ByteOrder order)
      : p_(p), size_(size), swap_(order != native_order()) {}
  [[nodiscard]] bool ok() const { return ok_; }
  void u8(std::size_t at, std::uint8_t& v, unsigned max = 255) {
    v = p_[at];
    if (v > max) ok_ = false;
  }
  void i8(std::size_t at, std::int8_t& v) { v = static_cast<std::int8_t>(p_[at]); }
  void u16(std::size_t at, std::uint16_t& v) {
    v = get<std::uint16_t>(at);
    if (swap_) v = bswap(v);
  }
  void u32(std::size_t at, std::uint32_t& v) {
    v = get<std::uint32_t>(at);
    if (swap_) v = bswap(v);
  }
  void f32(std::size_t at, float& v) {
    std::uint32_t w = 0;
    u32(at, w);
    v = std::bit_cast<float>(w);
  }
  void f64(std::size_t at, double& v) {
    auto w = get<std::uint64_t>(at);
    if (swap_) w = bswap(w);
    v = std::bit_cast<double>(w);
  }
  template <std::size_t N>
  void u32s(std::size_t at, std::array<std::uint32_t, N>& v) {
    for (std::size_t i = 0; i < N; ++i) u32(at + 4 * i, v[i]);
  }
  void flag(std::size_t at, int bit, bool& v) { v = ((p_[at] >> bit) & 1U) != 0; }
  template <class T>
  void bits(std::size_t at, int lo, int count, T& v, const char* /*name*/, unsigned max = 255) {
    const unsigned u = (p_[at] >> lo) & ((1U << count) - 1U);
    v = static_cast<T>(u);
    if (u > max) ok_ = false;
  }
  // Checked by decode() on the leading packet before any packet is read.
  void major_version(std::size_t /*at*/) {}
  void byte_swap_magic(std::size_t /*at*/) {}
  // The text runs from `at` to its NUL, which must lie inside the packet.
  void text(std::size_t at, IgMessage& m) {
    std::size_t n = 0;
    while (at + n < size_ && p_[at + n] != 0) ++n;
    if (at + n == size_ || n > IgMessage::kMaxText) {
      ok_ = false;
      return;
    }
    std::copy_n(reinterpret_cast<const char*>(p_ + at), n, m.text.begin());
  }

 private:
  template <class T>
  [[nodiscard]] T get(std::size_t at) const {
    T v;
    std::memcpy(&v, p_ + at, sizeof v);
    return v;
  }
  const std::uint8_t* p_;
  std::size_t size_;
  bool swap_;
  bool ok_ = true;
};

// The packet as the walk sees it: read-only to the writer, filled in by the reader.
template <class Walk, class P>
using Fields = std::conditional_t<Walk::kWrites, const P&, P&>;

// The layouts: ICD tables, byte offsets from the packet's start (bytes 0 and 1, id and size,
// are the walkers'); bytes not named are reserved and zero.
template <class W>
void describe(W& w, Fields<W, IgControl> p) {
  w.major_version(2);
  w.i8(3, p.database_number);
  w.bits(4, 0, 2, p.ig_mode, "IG mode");
  w.flag(4, 2, p.timestamp_valid);
  w.flag(4, 3, p.extrapolation_enable);
  w.bits(4, 4, 4, p.minor_version, "minor version");
  w.byte_swap_magic(6);
  w.u32(8, p.host_frame);
  w.u32(12, p.timestamp_10us);
  w.u32(16, p.last_ig_frame);
}

template <class W>
void describe(W& w, Fields<W, EntityControl> p) {
  w.u16(2, p.entity_id);
  w.bits(4, 0, 2, p.entity_state, "entity state", 2);
  w.flag(4, 2, p.attach_state);
  w.flag(4, 3, p.collision_detection);
  w.flag(4, 4, p.inherit_alpha);
  w.bits(4, 5, 2, p.ground_clamp, "ground/ocean clamp", 2);
  w.flag(5, 0, p.animation_direction);
  w.flag(5, 1, p.animation_loop);
  w.bits(5, 2, 2, p.animation_state, "animation state");
  w.flag(5, 4, p.extrapolation_enable);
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

template <class W>
void describe(W& w, Fields<W, ComponentControl> p) {
  w.u16(2, p.component_id);
  w.u16(4, p.instance_id);
  w.bits(6, 0, 6, p.component_class, "component class");
  w.u8(7, p.component_state);
  w.u32s(8, p.data);
}

template <class W>
void describe(W& w, Fields<W, ShortComponentControl> p) {
  w.u16(2, p.component_id);
  w.u16(4, p.instance_id);
  w.bits(6, 0, 6, p.component_class, "component class");
  w.u8(7, p.component_state);
  w.u32s(8, p.data);
}

template <class W>
void describe(W& w, Fields<W, RateControl> p) {
  w.u16(2, p.entity_id);
  w.u8(4, p.articulated_part_id);
  w.flag(5, 0, p.apply_to_articulated_part);
  w.flag(5, 1, p.coordinate_system);
  w.f32(8, p.x_m_s);
  w.f32(12, p.y_m_s);
  w.f32(16, p.z_m_s);
  w.f32(20, p.roll_deg_s);
  w.f32(24, p.pitch_deg_s);
  w.f32(28, p.yaw_deg_s);
}

template <class W>
void describe(W& w, Fields<W, CelestialSphereControl> p) {
  w.u8(2, p.hour, 23);
  w.u8(3, p.minute, 59);
  w.flag(4, 0, p.ephemeris_enable);
  w.flag(4, 1, p.sun_enable);
  w.flag(4, 2, p.moon_enable);
  w.flag(4, 3, p.star_enable);
  w.flag(4, 4, p.date_time_valid);
  w.u32(8, p.date_mmddyyyy);
  w.f32(12, p.star_intensity_pct);
}

template <class W>
void describe(W& w, Fields<W, AtmosphereControl> p) {
  w.flag(2, 0, p.atmospheric_model_enable);
  w.u8(3, p.humidity_pct);
  w.f32(4, p.air_temperature_c);
  w.f32(8, p.visibility_m);
  w.f32(12, p.horizontal_wind_m_s);
  w.f32(16, p.vertical_wind_m_s);
  w.f32(20, p.wind_direction_deg);
  w.f32(24, p.barometric_pressure_hpa);
}

template <class W>
void describe(W& w, Fields<W, EnvironmentalRegionControl> p) {
  w.u16(2, p.region_id);
  w.bits(4, 0, 2, p.region_state, "region state", 2);
  w.flag(4, 2, p.merge_weather);
  w.flag(4, 3, p.merge_aerosol);
  w.flag(4, 4, p.merge_maritime);
  w.flag(4, 5, p.merge_terrestrial);
  w.f64(8, p.lat_deg);
  w.f64(16, p.lon_deg);
  w.f32(24, p.size_x_m);
  w.f32(28, p.size_y_m);
  w.f32(32, p.corner_radius_m);
  w.f32(36, p.rotation_deg);
  w.f32(40, p.transition_perimeter_m);
}

template <class W>
void describe(W& w, Fields<W, WeatherControl> p) {
  w.u16(2, p.entity_region_id);
  w.u8(4, p.layer_id);
  w.u8(5, p.humidity_pct);
  w.flag(6, 0, p.weather_enable);
  w.flag(6, 1, p.scud_enable);
  w.flag(6, 2, p.random_winds);
  w.flag(6, 3, p.random_lightning);
  w.bits(6, 4, 4, p.cloud_type, "cloud type");
  w.bits(7, 0, 2, p.scope, "scope", 2);
  w.bits(7, 2, 3, p.severity, "severity", 5);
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

template <class W>
void describe(W& w, Fields<W, ViewControl> p) {
  w.u16(2, p.view_id);
  w.u8(4, p.group_id);
  w.flag(5, 0, p.x_enable);
  w.flag(5, 1, p.y_enable);
  w.flag(5, 2, p.z_enable);
  w.flag(5, 3, p.roll_enable);
  w.flag(5, 4, p.pitch_enable);
  w.flag(5, 5, p.yaw_enable);
  w.u16(6, p.entity_id);
  w.f32(8, p.x_m);
  w.f32(12, p.y_m);
  w.f32(16, p.z_m);
  w.f32(20, p.roll_deg);
  w.f32(24, p.pitch_deg);
  w.f32(28, p.yaw_deg);
}

template <class W>
void describe(W& w, Fields<W, ViewDefinition> p) {
  w.u16(2, p.view_id);
  w.u8(4, p.group_id);
  w.flag(5, 0, p.near_enable);
  w.flag(5, 1, p.far_enable);
  w.flag(5, 2, p.left_enable);
  w.flag(5, 3, p.right_enable);
  w.flag(5, 4, p.top_enable);
  w.flag(5, 5, p.bottom_enable);
  w.bits(5, 6, 2, p.mirror_mode, "mirror mode");
  w.bits(6, 0, 3, p.pixel_replication, "pixel replication");
  w.flag(6, 3, p.projection_orthographic);
  w.flag(6, 4, p.reorder);
  w.bits(6, 5, 3, p.view_type, "view type");
  w.f32(8, p.near_m);
  w.f32(12, p.far_m);
  w.f32(16, p.left_deg);
  w.f32(20, p.right_deg);
  w.f32(24, p.top_deg);
  w.f32(28, p.bottom_deg);
}

template <class W>
void describe(W& w, Fields<W, StartOfFrame> p) {
  w.major_version(2);
  w.i8(3, p.database_number);
  w.u8(4, p.ig_status);
  w.bits(5, 0, 2, p.ig_mode, "IG mode");
  w.flag(5, 2, p.timestamp_valid);
  w.flag(5, 3, p.earth_reference_model_host_defined);
  w.bits(5, 4, 4, p.minor_version, "minor version");
  w.byte_swap_magic(6);
  w.u32(8, p.ig_frame);
  w.u32(12, p.timestamp_10us);
  w.u32(16, p.last_host_frame);
}

template <class W>
void describe(W& w, Fields<W, IgMessage> p) {
  w.u16(2, p.message_id);
  w.text(4, p);
}

// Each packet type's id, fixed size (0: variable) and name, in the Packet variant's order.
struct PacketSpec {
  PacketId id;
  std::size_t size;
  std::string_view name;
};
constexpr PacketSpec kSpecs[] = {
    {PacketId::ig_control, 24, "IG Control"},
    {PacketId::entity_control, 48, "Entity Control"},
    {PacketId::component_control, 32, "Component Control"},
    {PacketId::short_component_control, 16, "Short Component Control"},
    {PacketId::rate_control, 32, "Rate Control"},
    {PacketId::celestial_sphere_control, 16, "Celestial Sphere Control"},
    {PacketId::atmosphere_control, 32, "Atmosphere Control"},
    {PacketId::environmental_region_control, 48, "Environmental Region Control"},
    {PacketId::weather_control, 56, "Weather Control"},
    {PacketId::view_control, 32, "View Control"},
    {PacketId::view_definition, 32, "View Definition"},
    {PacketId::start_of_frame, 24, "Start of Frame"},
    {PacketId::ig_message, 0, "IG Message"},
};
static_assert(std::size(kSpecs) == std::variant_size_v<Packet>);
constexpr std::size_t kIgControlSize = kSpecs[0].size;
constexpr std::size_t kIgMessageMaxSize = 104;

// The spec of a packet id, nullptr for an id this codec does not read.
const PacketSpec* spec_of(std::uint8_t id) {
  for (const PacketSpec& s : kSpecs) {
    if (static_cast<std::uint8_t>(s.id) == id) return &s;
  }
  return nullptr;
}

// Reads the packet of variant index `index` into `slot` (a datagram's packets are written once,
// not copied); false for a field out of its range.
template <std::size_t... I>
bool read_packet(std::size_t index, PacketReader& r, Packet& slot, std::index_sequence<I...>) {
  (void)((index == I ? (describe(r, slot.emplace<I>()), true) : false) || ...);
  return r.ok();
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
  return kSpecs[p.index()].id;
}

std::string_view to_string(PacketId id) {
  const PacketSpec* s = spec_of(static_cast<std::uint8_t>(id));
  return s != nullptr ? s->name : "unknown";
}

std::size_t fixed_size(std::uint8_t id) {
  const PacketSpec* s = spec_of(id);
  return s != nullptr ? s->size : 0;
}

std::size_t size_of(const Packet& p) {
  if (const auto* m = std::get_if<IgMessage>(&p)) {
    // Id, size, message id, the text and its NUL, rounded up to 8 bytes.
    return (4 + m->view().size() + 1 + 7) / 8 * 8;
  }
  return fixed_size(static_cast<std::uint8_t>(id_of(p)));
}

void append(std::vector<std::uint8_t>& out, const Packet& p, ByteOrder order) {
  std::visit(
      [&](const auto& packet) {
        PacketWriter w(out, order, id_of(p), size_of(p));
        describe(w, packet);
      },
      p);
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
    const PacketSpec* spec = spec_of(id);
    if (spec == nullptr) {
      ++out.skipped;
      at += size;
      continue;
    }
    if (spec->size != 0 ? size != spec->size : size > kIgMessageMaxSize) {
      return fail(DecodeError::bad_packet_size, at + 1);
    }
    if (at != 0 && (spec->id == PacketId::ig_control || spec->id == PacketId::start_of_frame)) {
      return fail(DecodeError::more_than_one_control, at);
    }
    Packet p;
    PacketReader r(datagram.data() + at, size, out.order);
    if (!read_packet(static_cast<std::size_t>(spec - kSpecs), r, p,
                     std::make_index_sequence<std::size(kSpecs)>{})) {
      return fail(DecodeError::bad_field, at);
    }
    out.packets.push_back(p);
    at += size;
  }
  return {true, DecodeError::too_short, datagram.size()};
}

}  // namespace caligo::protocol::cigi
