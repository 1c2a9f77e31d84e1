// CIGI 3.3 (SISO-STD-013, the Common Image Generator Interface): the packets a lightpoint image
// generator needs, by the ICD's byte layouts, in either byte order. Host to IG: IG Control (1),
// Entity Control (2), Component Control (4), Short Component Control (5), Rate Control (8),
// Celestial Sphere Control (9), Atmosphere Control (10), Environmental Region Control (11),
// Weather Control (12), View Control (16), View Definition (21); IG to host: Start of Frame (101)
// and IG Message (117). What caligo makes of them: docs/cigi.md.
//
// A message (one UDP datagram) starts with IG Control (host to IG) or Start of Frame (IG to
// host), whose byte-swap magic tells the sender's byte order: 0x8000 as written by the sender, so
// bytes 80 00 are big-endian and 00 80 little-endian. Every packet carries its id and its size;
// decoding checks each size against its id, skips packets it does not know by their size field,
// refuses a major version other than 3, and never reads past the datagram's end.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string_view>
#include <variant>
#include <vector>

namespace caligo::protocol::cigi {

enum class ByteOrder : std::uint8_t { big, little };

inline constexpr std::uint8_t kMajorVersion = 3;
inline constexpr std::uint8_t kMinorVersion = 3;
inline constexpr std::uint16_t kByteSwapMagic = 0x8000;
// The largest datagram caligo reads or writes (a host's frame rarely needs 1 KB).
inline constexpr std::size_t kMaxDatagram = 65507;

enum class PacketId : std::uint8_t {
  ig_control = 1,
  entity_control = 2,
  component_control = 4,
  short_component_control = 5,
  rate_control = 8,
  celestial_sphere_control = 9,
  atmosphere_control = 10,
  environmental_region_control = 11,
  weather_control = 12,
  view_control = 16,
  view_definition = 21,
  start_of_frame = 101,
  ig_message = 117,
};

enum class IgMode : std::uint8_t { reset_standby = 0, operate = 1, debug = 2, offline = 3 };

// 1, 24 bytes. The first packet of every host-to-IG message.
struct IgControl {
  std::int8_t database_number = 0;  // 0: no change; 1..127 load; negative: (IG reply) loaded
  IgMode ig_mode = IgMode::operate;
  bool timestamp_valid = false;
  bool extrapolation_enable = false;
  std::uint8_t minor_version = kMinorVersion;
  std::uint32_t host_frame = 0;
  std::uint32_t timestamp_10us = 0;  // units of 10 µs
  std::uint32_t last_ig_frame = 0;   // the IG frame of the last Start of Frame the host read
  bool operator==(const IgControl&) const = default;
};

// 2, 48 bytes. Entity 0 is the ownship.
struct EntityControl {
  std::uint16_t entity_id = 0;
  std::uint8_t entity_state = 1;  // 0 inactive/standby, 1 active, 2 destroyed
  bool attach_state = false;      // false: detached, position is geodetic
  bool collision_detection = false;
  bool inherit_alpha = false;
  std::uint8_t ground_clamp = 0;  // 0 none, 1 non-conformal, 2 conformal
  bool animation_direction = false;
  bool animation_loop = false;
  std::uint8_t animation_state = 0;  // 0 stop, 1 pause, 2 play, 3 continue
  bool extrapolation_enable = false;
  std::uint8_t alpha = 255;
  std::uint16_t entity_type = 0;
  std::uint16_t parent_id = 0;
  float roll_deg = 0.0f, pitch_deg = 0.0f, yaw_deg = 0.0f;  // yaw: true heading
  double lat_deg = 0.0, lon_deg = 0.0, alt_m = 0.0;         // WGS-84; offsets in m when attached
  bool operator==(const EntityControl&) const = default;
};

// 4, 32 bytes, and 5, 16 bytes: the generic controls; class, id and instance say what is meant
// (caligo's own: docs/cigi.md). The data words travel as 32-bit words.
struct ComponentControl {
  std::uint16_t component_id = 0;
  std::uint16_t instance_id = 0;
  std::uint8_t component_class = 0;  // 0..63
  std::uint8_t component_state = 0;
  std::array<std::uint32_t, 6> data{};
  bool operator==(const ComponentControl&) const = default;
};
struct ShortComponentControl {
  std::uint16_t component_id = 0;
  std::uint16_t instance_id = 0;
  std::uint8_t component_class = 0;  // 0..63
  std::uint8_t component_state = 0;
  std::array<std::uint32_t, 2> data{};
  bool operator==(const ShortComponentControl&) const = default;
};

// 8, 32 bytes.
struct RateControl {
  std::uint16_t entity_id = 0;
  std::uint8_t articulated_part_id = 0;
  bool apply_to_articulated_part = false;
  bool coordinate_system = false;  // false: world/parent, true: local
  float x_m_s = 0.0f, y_m_s = 0.0f, z_m_s = 0.0f;
  float roll_deg_s = 0.0f, pitch_deg_s = 0.0f, yaw_deg_s = 0.0f;
  bool operator==(const RateControl&) const = default;
};

// 9, 16 bytes. Time of day in UTC; date as the decimal number MMDDYYYY.
struct CelestialSphereControl {
  std::uint8_t hour = 0, minute = 0;
  bool ephemeris_enable = true;
  bool sun_enable = true, moon_enable = true, star_enable = true;
  bool date_time_valid = true;
  std::uint32_t date_mmddyyyy = 1012000;
  float star_intensity_pct = 100.0f;
  bool operator==(const CelestialSphereControl&) const = default;
};

// 10, 32 bytes.
struct AtmosphereControl {
  bool atmospheric_model_enable = false;
  std::uint8_t humidity_pct = 0;
  float air_temperature_c = 15.0f;
  float visibility_m = 0.0f;
  float horizontal_wind_m_s = 0.0f, vertical_wind_m_s = 0.0f, wind_direction_deg = 0.0f;
  float barometric_pressure_hpa = 1013.25f;
  bool operator==(const AtmosphereControl&) const = default;
};

// 11, 48 bytes.
struct EnvironmentalRegionControl {
  std::uint16_t region_id = 0;
  std::uint8_t region_state = 0;  // 0 inactive, 1 active, 2 destroyed
  bool merge_weather = false, merge_aerosol = false, merge_maritime = false,
       merge_terrestrial = false;
  double lat_deg = 0.0, lon_deg = 0.0;
  float size_x_m = 0.0f, size_y_m = 0.0f, corner_radius_m = 0.0f, rotation_deg = 0.0f,
        transition_perimeter_m = 0.0f;
  bool operator==(const EnvironmentalRegionControl&) const = default;
};

// 12, 56 bytes. Layer 0 is ground fog; 1..3 cloud layers; 4.. precipitation and obscurants.
struct WeatherControl {
  std::uint16_t entity_region_id = 0;
  std::uint8_t layer_id = 0;
  std::uint8_t humidity_pct = 0;
  bool weather_enable = false, scud_enable = false, random_winds = false, random_lightning = false;
  std::uint8_t cloud_type = 0;  // 0..15
  std::uint8_t scope = 0;       // 0 global, 1 regional, 2 entity
  std::uint8_t severity = 0;    // 0..5
  float air_temperature_c = 0.0f;
  float visibility_m = 0.0f;
  float scud_frequency_pct = 0.0f, coverage_pct = 0.0f;
  float base_elevation_m = 0.0f, thickness_m = 0.0f, transition_band_m = 0.0f;
  float horizontal_wind_m_s = 0.0f, vertical_wind_m_s = 0.0f, wind_direction_deg = 0.0f;
  float barometric_pressure_hpa = 0.0f;
  float aerosol_g_m3 = 0.0f;
  bool operator==(const WeatherControl&) const = default;
};

// 16, 32 bytes. The eye relative to its entity: x forward, y right, z down (the entity's body
// axes), angles relative to the entity's.
struct ViewControl {
  std::uint16_t view_id = 0;
  std::uint8_t group_id = 0;
  bool x_enable = false, y_enable = false, z_enable = false;
  bool roll_enable = false, pitch_enable = false, yaw_enable = false;
  std::uint16_t entity_id = 0;
  float x_m = 0.0f, y_m = 0.0f, z_m = 0.0f;
  float roll_deg = 0.0f, pitch_deg = 0.0f, yaw_deg = 0.0f;
  bool operator==(const ViewControl&) const = default;
};

// 21, 32 bytes.
struct ViewDefinition {
  std::uint16_t view_id = 0;
  std::uint8_t group_id = 0;
  bool near_enable = false, far_enable = false, left_enable = false, right_enable = false,
       top_enable = false, bottom_enable = false;
  std::uint8_t mirror_mode = 0;        // 0..3
  std::uint8_t pixel_replication = 0;  // 0..7
  bool projection_orthographic = false;
  bool reorder = false;
  std::uint8_t view_type = 0;  // 0..7
  float near_m = 0.0f, far_m = 0.0f;
  float left_deg = 0.0f, right_deg = 0.0f, top_deg = 0.0f, bottom_deg = 0.0f;
  bool operator==(const ViewDefinition&) const = default;
};

// 101, 24 bytes. The first packet of every IG-to-host message.
struct StartOfFrame {
  std::int8_t database_number = 0;
  std::uint8_t ig_status = 0;  // 0: no error
  IgMode ig_mode = IgMode::operate;
  bool timestamp_valid = false;
  bool earth_reference_model_host_defined = false;  // false: WGS-84
  std::uint8_t minor_version = kMinorVersion;
  std::uint32_t ig_frame = 0;
  std::uint32_t timestamp_10us = 0;
  std::uint32_t last_host_frame = 0;
  bool operator==(const StartOfFrame&) const = default;
};

// 117, 8..104 bytes: a message id and up to 99 characters of text, NUL-terminated, the packet
// padded with NULs to a multiple of 8 bytes.
struct IgMessage {
  static constexpr std::size_t kMaxText = 99;
  std::uint16_t message_id = 0;
  std::array<char, kMaxText + 1> text{};  // NUL-terminated
  [[nodiscard]] std::string_view view() const;
  void set(std::string_view s);  // cut at kMaxText characters
  bool operator==(const IgMessage&) const = default;
};

using Packet =
    std::variant<IgControl, EntityControl, ComponentControl, ShortComponentControl, RateControl,
                 CelestialSphereControl, AtmosphereControl, EnvironmentalRegionControl,
                 WeatherControl, ViewControl, ViewDefinition, StartOfFrame, IgMessage>;

PacketId id_of(const Packet& p);
std::string_view to_string(PacketId id);
// The packet's size on the wire (fixed by its id; IG Message's by its text).
std::size_t size_of(const Packet& p);
// The fixed size of a known packet id, 0 for IG Message (variable) and unknown ids.
std::size_t fixed_size(std::uint8_t id);

// Appends the packet's bytes in `order` (reserved fields zero). std::invalid_argument for a
// field out of its bit range (a class above 63, a mode above 3, ...), naming it.
void append(std::vector<std::uint8_t>& out, const Packet& p, ByteOrder order);
std::vector<std::uint8_t> encode(std::span<const Packet> packets, ByteOrder order);

// Why a datagram was dropped.
enum class DecodeError : std::uint8_t {
  too_short,              // shorter than the leading packet
  no_leading_control,     // the first packet is not IG Control / Start of Frame
  bad_byte_swap_magic,    // neither 80 00 nor 00 80
  wrong_major_version,    // not 3
  wrong_minor_version,    // not 3.3 (the layouts differ before it)
  truncated_packet,       // a packet's size runs past the datagram's end
  bad_packet_size,        // a size other than its id's (or 0, or not a multiple of 8)
  bad_field,              // an enumeration out of range, an IG Message without its NUL
  more_than_one_control,  // a second IG Control / Start of Frame in one datagram
};
std::string_view to_string(DecodeError e);

struct DecodedMessage {
  ByteOrder order = ByteOrder::big;
  std::vector<Packet> packets;  // in datagram order, the leading control first
  int skipped = 0;              // packets of ids this codec does not read, skipped by size
  void clear() {
    packets.clear();
    skipped = 0;
  }
};

struct DecodeResult {
  bool ok = false;
  DecodeError error = DecodeError::too_short;
  std::size_t offset = 0;  // where the fault is (bytes into the datagram)
};

// Decodes one datagram into `out` (cleared first; reuse it and its vector keeps its capacity).
// On an error `out` holds the packets before the fault, which the caller should drop with it.
DecodeResult decode(std::span<const std::uint8_t> datagram, DecodedMessage& out);

}  // namespace caligo::protocol::cigi
