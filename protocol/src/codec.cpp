#include "caligo/protocol/codec.hpp"

#include <optional>
#include <stdexcept>
#include <string>

#include "caligo/protocol/crc32c.hpp"

namespace caligo::protocol {
namespace {

constexpr std::uint8_t kMagic[4] = {0x43, 0x4C, 0x47, 0x31};  // "CLG1"

// Little-endian writer over a buffer known to be large enough (the sizing pass said so).
class Writer {
 public:
  explicit Writer(std::uint8_t* p) : p_(p) {}
  void u8(std::uint8_t v) { *p_++ = v; }
  void u16(std::uint16_t v) {
    u8(static_cast<std::uint8_t>(v)), u8(static_cast<std::uint8_t>(v >> 8));
  }
  void u32(std::uint32_t v) {
    u16(static_cast<std::uint16_t>(v)), u16(static_cast<std::uint16_t>(v >> 16));
  }
  void u64(std::uint64_t v) {
    u32(static_cast<std::uint32_t>(v)), u32(static_cast<std::uint32_t>(v >> 32));
  }
  void i16(std::int16_t v) { u16(static_cast<std::uint16_t>(v)); }
  void i32(std::int32_t v) { u32(static_cast<std::uint32_t>(v)); }
  void point(const WirePoint& q, std::uint8_t version) {
    i16(q.x), i16(q.y), u16(q.code), u8(q.blank ? 1 : 0), u8(0);
    if (version >= kColourVersion) u16(q.gun[0]), u16(q.gun[1]), u16(q.gun[2]), u16(0);
  }
  [[nodiscard]] std::uint8_t* at() const { return p_; }

 private:
  std::uint8_t* p_;
};

// Little-endian reads at fixed offsets of a span whose size was checked first.
std::uint16_t rd16(const std::uint8_t* p) {
  return static_cast<std::uint16_t>(p[0] | (p[1] << 8));
}
std::uint32_t rd32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(rd16(p)) | (static_cast<std::uint32_t>(rd16(p + 2)) << 16);
}
std::uint64_t rd64(const std::uint8_t* p) {
  return static_cast<std::uint64_t>(rd32(p)) | (static_cast<std::uint64_t>(rd32(p + 4)) << 32);
}

bool known_type(std::uint8_t t) {
  return t >= 1 && t <= 12;
}

std::size_t fixed_payload(MessageType t) {
  switch (t) {
    case MessageType::hello:
      return 4;
    case MessageType::capabilities:
      return 24;
    case MessageType::list_chunk:
      return 0;  // variable
    case MessageType::commit:
      return 16;
    case MessageType::ack:
      return 8;
    case MessageType::nak:
      return 8;
    case MessageType::status:
      return 48;
    case MessageType::heartbeat:
      return 8;
    case MessageType::param_set:
      return 8;
    case MessageType::param_get:
      return 4;
    case MessageType::param_value:
      return 8;
    case MessageType::status_request:
      return 0;
  }
  return 0;
}

}  // namespace

WirePoint PointsView::operator[](std::size_t i) const {
  if (!bytes_.empty()) {
    const std::uint8_t* p = bytes_.data() + i * point_size(version_);
    WirePoint q{static_cast<std::int16_t>(rd16(p)), static_cast<std::int16_t>(rd16(p + 2)),
                rd16(p + 4), (p[6] & 1) != 0};
    if (version_ >= kColourVersion) q.gun = {rd16(p + 8), rd16(p + 10), rd16(p + 12)};
    return q;
  }
  return points_[i];
}

std::string_view to_string(MessageType t) {
  switch (t) {
    case MessageType::hello:
      return "hello";
    case MessageType::capabilities:
      return "capabilities";
    case MessageType::list_chunk:
      return "list_chunk";
    case MessageType::commit:
      return "commit";
    case MessageType::ack:
      return "ack";
    case MessageType::nak:
      return "nak";
    case MessageType::status:
      return "status";
    case MessageType::heartbeat:
      return "heartbeat";
    case MessageType::param_set:
      return "param_set";
    case MessageType::param_get:
      return "param_get";
    case MessageType::param_value:
      return "param_value";
    case MessageType::status_request:
      return "status_request";
  }
  return "unknown";
}

std::string_view to_string(NakReason r) {
  switch (r) {
    case NakReason::bad_magic:
      return "bad magic";
    case NakReason::unsupported_version:
      return "unsupported version";
    case NakReason::bad_crc:
      return "bad CRC";
    case NakReason::bad_length:
      return "bad length";
    case NakReason::unknown_type:
      return "unknown type";
    case NakReason::bad_flags:
      return "bad flags";
    case NakReason::bad_field:
      return "bad field value";
    case NakReason::chunk_conflict:
      return "chunk conflicts with one received";
    case NakReason::incomplete_list:
      return "commit of an incomplete list";
    case NakReason::list_crc_mismatch:
      return "commit CRC mismatch";
    case NakReason::list_too_large:
      return "list too large";
    case NakReason::unknown_parameter:
      return "unknown parameter";
  }
  return "unknown reason";
}

MessageType type_of(const Message& m) {
  return static_cast<MessageType>(m.index() + 1);  // the variant follows the type numbers
}

std::size_t payload_size(const Message& m) {
  if (const auto* c = std::get_if<ListChunk>(&m)) {
    return kChunkHeadSize + c->points.size() * point_size(c->points.version());
  }
  return fixed_payload(type_of(m));
}

std::size_t encode_frame(const Message& m, std::uint32_t sequence, std::uint16_t flags,
                         std::span<std::uint8_t> out) {
  const std::size_t payload = payload_size(m);
  if (payload > kMaxPayload) throw std::length_error("protocol: payload over 65536 bytes");
  const std::size_t size = kHeaderSize + payload + kTrailerSize;
  if (out.size() < size) throw std::length_error("protocol: output buffer too small");
  if ((flags & ~kFlagAckRequested) != 0) throw std::invalid_argument("protocol: unknown flags");
  const auto* chunk = std::get_if<ListChunk>(&m);
  const std::uint8_t version = chunk != nullptr ? chunk->points.version() : kVersion;
  if (version < kVersion || version > kMaxVersion) {
    throw std::invalid_argument("protocol: points of an unknown protocol version");
  }
  Writer w(out.data());
  for (std::uint8_t b : kMagic) w.u8(b);
  w.u8(version);
  w.u8(static_cast<std::uint8_t>(type_of(m)));
  w.u16(flags);
  w.u32(sequence);
  w.u32(static_cast<std::uint32_t>(payload));
  std::visit(
      [&](const auto& msg) {
        using T = std::decay_t<decltype(msg)>;
        if constexpr (std::is_same_v<T, Hello>) {
          w.u16(msg.min_version), w.u16(msg.max_version);
        } else if constexpr (std::is_same_v<T, Capabilities>) {
          w.u16(msg.version), w.u16(msg.firmware_version), w.u32(msg.max_points);
          w.u32(msg.max_chunk_payload), w.u32(msg.field_period_ns), w.u32(msg.field_budget_ns);
          w.u16(msg.intensity_format), w.u16(0);
        } else if constexpr (std::is_same_v<T, ListChunk>) {
          if (msg.list_id == 0 || msg.chunk_count == 0 || msg.chunk_index >= msg.chunk_count) {
            throw std::invalid_argument("protocol: chunk needs a list id and index < count");
          }
          w.u32(msg.list_id), w.u16(msg.chunk_index), w.u16(msg.chunk_count);
          w.u32(msg.total_points), w.u32(msg.first_point);
          const std::span<const std::uint8_t> wire = msg.points.wire_bytes();
          if (!wire.empty()) {
            std::memcpy(w.at(), wire.data(), wire.size());
            w = Writer(w.at() + wire.size());
          } else {
            for (std::size_t i = 0; i < msg.points.size(); ++i) w.point(msg.points[i], version);
          }
        } else if constexpr (std::is_same_v<T, Commit>) {
          if (msg.list_id == 0) throw std::invalid_argument("protocol: commit needs a list id");
          w.u32(msg.list_id), w.u32(msg.total_points), w.u32(msg.points_crc), w.u32(msg.field);
        } else if constexpr (std::is_same_v<T, Ack>) {
          w.u32(msg.sequence), w.u8(static_cast<std::uint8_t>(msg.type)), w.u8(0), w.u16(0);
        } else if constexpr (std::is_same_v<T, Nak>) {
          w.u32(msg.sequence), w.u16(static_cast<std::uint16_t>(msg.reason)), w.u16(msg.detail);
        } else if constexpr (std::is_same_v<T, Status>) {
          w.u32(msg.current_list), w.u32(msg.pending_list), w.u64(msg.fields_drawn);
          w.u32(msg.field), w.u32(msg.frames_rejected), w.u32(msg.lists_lost);
          w.u32(msg.watchdog_blanks), w.u32(msg.faults);
          w.i16(msg.deflection_temp_centi_c), w.i16(msg.supply_temp_centi_c);
          w.u32(msg.last_beam_time_ns), w.u32(msg.fields_cut);
        } else if constexpr (std::is_same_v<T, Heartbeat>) {
          w.u64(msg.clock_ns);
        } else if constexpr (std::is_same_v<T, ParamSet> || std::is_same_v<T, ParamValue>) {
          w.u16(static_cast<std::uint16_t>(msg.parameter)), w.u16(0), w.i32(msg.value);
        } else if constexpr (std::is_same_v<T, ParamGet>) {
          w.u16(static_cast<std::uint16_t>(msg.parameter)), w.u16(0);
        } else {
          static_assert(std::is_same_v<T, StatusRequest>);
        }
      },
      m);
  const std::uint32_t crc =
      crc32c(std::span<const std::uint8_t>(out.data(), kHeaderSize + payload));
  Writer(out.data() + kHeaderSize + payload).u32(crc);
  return size;
}

std::vector<std::uint8_t> encode_frame(const Message& m, std::uint32_t sequence,
                                       std::uint16_t flags) {
  std::vector<std::uint8_t> out(frame_size(m));
  encode_frame(m, sequence, flags, out);
  return out;
}

namespace {

// A list chunk's payload (its size already checked against the record size); the offset of the
// first field that breaks the spec, or none.
std::optional<std::size_t> read_list_chunk(const std::uint8_t* p, std::size_t len,
                                           std::uint8_t version, Message& out) {
  const std::size_t record = point_size(version);
  ListChunk c;
  c.list_id = rd32(p), c.chunk_index = rd16(p + 4), c.chunk_count = rd16(p + 6);
  c.total_points = rd32(p + 8), c.first_point = rd32(p + 12);
  if (c.list_id == 0) return 0;
  if (c.chunk_count == 0) return 6;
  if (c.chunk_index >= c.chunk_count) return 4;
  const std::span<const std::uint8_t> pts(p + kChunkHeadSize, len - kChunkHeadSize);
  const std::uint64_t n = pts.size() / record;
  if (static_cast<std::uint64_t>(c.first_point) + n > c.total_points) return 12;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t* q = &pts[i * record];
    const std::size_t at = kChunkHeadSize + i * record;
    if ((q[6] & ~1u) != 0) return at + 6;
    if (q[7] != 0) return at + 7;
    if (record == kColourPointSize) {
      // A lit point needs some beam on some gun.
      if ((q[6] & 1u) == 0 && rd16(q + 8) == 0 && rd16(q + 10) == 0 && rd16(q + 12) == 0) {
        return at + 8;
      }
      if (rd16(q + 14) != 0) return at + 14;
    }
  }
  c.points = PointsView::wire(pts, version);
  out = c;
  return std::nullopt;
}

// A frame's payload by its type (its length already checked): the message into `out`, or the
// offset of the first field that breaks the spec.
std::optional<std::size_t> read_payload(MessageType type, std::uint8_t version,
                                        const std::uint8_t* p, std::size_t len, Message& out) {
  switch (type) {
    case MessageType::hello: {
      const Hello h{rd16(p), rd16(p + 2)};
      if (h.min_version == 0 || h.min_version > h.max_version) return 0;
      out = h;
      return std::nullopt;
    }
    case MessageType::capabilities: {
      Capabilities c{rd16(p),      rd16(p + 2),  rd32(p + 4), rd32(p + 8),
                     rd32(p + 12), rd32(p + 16), rd16(p + 20)};
      if (c.intensity_format != 1) return 20;
      if (rd16(p + 22) != 0) return 22;
      out = c;
      return std::nullopt;
    }
    case MessageType::list_chunk:
      return read_list_chunk(p, len, version, out);
    case MessageType::commit: {
      const Commit c{rd32(p), rd32(p + 4), rd32(p + 8), rd32(p + 12)};
      if (c.list_id == 0) return 0;
      out = c;
      return std::nullopt;
    }
    case MessageType::ack: {
      if (!known_type(p[4])) return 4;
      if (p[5] != 0 || rd16(p + 6) != 0) return 5;
      out = Ack{rd32(p), static_cast<MessageType>(p[4])};
      return std::nullopt;
    }
    case MessageType::nak: {
      const std::uint16_t r = rd16(p + 4);
      if (r < 1 || r > 12) return 4;
      out = Nak{rd32(p), static_cast<NakReason>(r), rd16(p + 6)};
      return std::nullopt;
    }
    case MessageType::status: {
      Status s;
      s.current_list = rd32(p), s.pending_list = rd32(p + 4), s.fields_drawn = rd64(p + 8);
      s.field = rd32(p + 16), s.frames_rejected = rd32(p + 20), s.lists_lost = rd32(p + 24);
      s.watchdog_blanks = rd32(p + 28), s.faults = rd32(p + 32);
      s.deflection_temp_centi_c = static_cast<std::int16_t>(rd16(p + 36));
      s.supply_temp_centi_c = static_cast<std::int16_t>(rd16(p + 38));
      s.last_beam_time_ns = rd32(p + 40);
      s.fields_cut = rd32(p + 44);
      if ((s.faults & ~0x3fu) != 0) return 32;
      out = s;
      return std::nullopt;
    }
    case MessageType::heartbeat:
      out = Heartbeat{rd64(p)};
      return std::nullopt;
    case MessageType::param_set:
    case MessageType::param_value: {
      if (rd16(p + 2) != 0) return 2;
      const auto id = static_cast<Parameter>(rd16(p));
      const auto value = static_cast<std::int32_t>(rd32(p + 4));
      if (type == MessageType::param_set) {
        out = ParamSet{id, value};
      } else {
        out = ParamValue{id, value};
      }
      return std::nullopt;
    }
    case MessageType::param_get:
      if (rd16(p + 2) != 0) return 2;
      out = ParamGet{static_cast<Parameter>(rd16(p))};
      return std::nullopt;
    case MessageType::status_request:
      out = StatusRequest{};
      return std::nullopt;
  }
  return std::nullopt;
}

}  // namespace

Decoded decode_frame(std::span<const std::uint8_t> b) {
  Decoded d;
  const auto bad = [&](NakReason r, std::uint32_t detail, std::size_t skip) {
    d.status = DecodeStatus::bad;
    d.reason = r;
    d.detail = static_cast<std::uint16_t>(std::min<std::uint32_t>(detail, 0xffff));
    d.size = skip;
    return d;
  };
  for (std::size_t i = 0; i < 4 && i < b.size(); ++i) {
    if (b[i] != kMagic[i])
      return bad(NakReason::bad_magic, 0, std::max<std::size_t>(1, resync_offset(b)));
  }
  if (b.size() < kHeaderSize) {
    d.status = DecodeStatus::need_more;
    d.size = kHeaderSize + kTrailerSize;
    return d;
  }
  d.header.sequence = rd32(b.data() + 8);
  d.header.flags = rd16(b.data() + 6);
  d.header.length = rd32(b.data() + 12);
  const std::uint8_t type = b[5];
  d.header.version = b[4];
  if (b[4] < kVersion || b[4] > kMaxVersion) {
    return bad(NakReason::unsupported_version, b[4], kHeaderSize);
  }
  if (d.header.length > kMaxPayload)
    return bad(NakReason::bad_length, d.header.length, kHeaderSize);
  const std::size_t size = kHeaderSize + d.header.length + kTrailerSize;
  if (b.size() < size) {
    d.status = DecodeStatus::need_more;
    d.size = size;
    return d;
  }
  const std::uint32_t crc = rd32(b.data() + kHeaderSize + d.header.length);
  if (crc32c(b.first(kHeaderSize + d.header.length)) != crc)
    return bad(NakReason::bad_crc, 0, size);
  // From here the frame is what its sender wrote: what remains is whether it follows the spec.
  if ((d.header.flags & ~kFlagAckRequested) != 0)
    return bad(NakReason::bad_flags, d.header.flags, size);
  if (!known_type(type)) return bad(NakReason::unknown_type, type, size);
  d.header.type = static_cast<MessageType>(type);
  // Only a chunk's records differ between versions: any other frame of version 2 is malformed.
  if (d.header.version != kVersion && d.header.type != MessageType::list_chunk) {
    return bad(NakReason::unsupported_version, d.header.version, size);
  }
  const std::uint8_t* p = b.data() + kHeaderSize;
  const std::size_t len = d.header.length;
  const std::size_t record = point_size(d.header.version);
  if (d.header.type == MessageType::list_chunk) {
    if (len < kChunkHeadSize || (len - kChunkHeadSize) % record != 0) {
      return bad(NakReason::bad_length, static_cast<std::uint32_t>(len), size);
    }
  } else if (len != fixed_payload(d.header.type)) {
    return bad(NakReason::bad_length, static_cast<std::uint32_t>(len), size);
  }
  if (const std::optional<std::size_t> at =
          read_payload(d.header.type, d.header.version, p, len, d.message)) {
    return bad(NakReason::bad_field, static_cast<std::uint32_t>(*at), size);
  }
  d.status = DecodeStatus::frame;
  d.size = size;
  return d;
}

std::size_t resync_offset(std::span<const std::uint8_t> b) {
  for (std::size_t i = 1; i < b.size(); ++i) {
    std::size_t k = 0;
    while (k < 4 && i + k < b.size() && b[i + k] == kMagic[k]) ++k;
    if (k == 4 || i + k == b.size()) return i;
  }
  return b.size();
}

std::uint32_t points_crc(std::span<const WirePoint> points, std::uint8_t version) {
  std::uint32_t crc = 0;
  std::uint8_t buf[kColourPointSize * 64];
  const std::size_t record = point_size(version);
  std::size_t i = 0;
  while (i < points.size()) {
    const std::size_t n = std::min<std::size_t>(64, points.size() - i);
    Writer w(buf);
    for (std::size_t k = 0; k < n; ++k) w.point(points[i + k], version);
    crc = crc32c(std::span<const std::uint8_t>(buf, n * record), crc);
    i += n;
  }
  return crc;
}

std::vector<std::uint8_t> encode_display_list(std::span<const WirePoint> points,
                                              std::uint32_t list_id, std::uint32_t field,
                                              std::size_t per_chunk, std::uint32_t& sequence,
                                              std::uint32_t* commit_sequence,
                                              std::uint8_t version) {
  if (version < kVersion || version > kMaxVersion) {
    throw std::invalid_argument("protocol: a display list in version " + std::to_string(version) +
                                ": this library speaks 1.." + std::to_string(kMaxVersion));
  }
  const std::size_t record = point_size(version);
  const std::size_t most_per_chunk = (kMaxPayload - kChunkHeadSize) / record;
  if (points.empty() || list_id == 0 || per_chunk == 0 || per_chunk > most_per_chunk) {
    throw std::invalid_argument("protocol: a display list needs points, a list id > 0 and 1.." +
                                std::to_string(most_per_chunk) + " points a chunk");
  }
  const std::size_t chunks = (points.size() + per_chunk - 1) / per_chunk;
  if (chunks > 0xffff) throw std::invalid_argument("protocol: a list takes at most 65535 chunks");
  std::vector<std::uint8_t> out;
  out.reserve(chunks * (kHeaderSize + kChunkHeadSize + kTrailerSize) + points.size() * record +
              frame_size(Commit{}));
  for (std::size_t c = 0; c < chunks; ++c) {
    ListChunk chunk;
    chunk.list_id = list_id;
    chunk.chunk_index = static_cast<std::uint16_t>(c);
    chunk.chunk_count = static_cast<std::uint16_t>(chunks);
    chunk.total_points = static_cast<std::uint32_t>(points.size());
    chunk.first_point = static_cast<std::uint32_t>(c * per_chunk);
    chunk.points = PointsView::of(
        points.subspan(c * per_chunk, std::min(per_chunk, points.size() - c * per_chunk)), version);
    const std::size_t at = out.size();
    out.resize(at + frame_size(chunk));
    encode_frame(chunk, sequence++, 0, std::span(out).subspan(at));
  }
  const Commit commit{list_id, static_cast<std::uint32_t>(points.size()),
                      points_crc(points, version), field};
  if (commit_sequence != nullptr) *commit_sequence = sequence;
  const std::size_t at = out.size();
  out.resize(at + frame_size(commit));
  encode_frame(commit, sequence++, kFlagAckRequested, std::span(out).subspan(at));
  return out;
}

}  // namespace caligo::protocol
