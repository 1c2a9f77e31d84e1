// The Ether Dream parsers on any bytes: a reply or broadcast is refused with ParseError or
// decodes to fields that encode back to the same bytes; the DAC's command parser walks any
// stream a command at a time without reading past it, and a data command's points re-encode to
// its bytes.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <span>
#include <vector>

#include "caligo/protocol/ether_dream.hpp"

namespace ed = caligo::protocol::ether_dream;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> bytes(data, size);
  std::vector<std::uint8_t> out;
  try {
    const ed::DacResponse r = ed::decode_response(bytes);
    ed::encode_response(out, r);
    if (out.size() != size || std::memcmp(out.data(), data, size) != 0) std::abort();
  } catch (const ed::ParseError&) {
  }
  out.clear();
  try {
    const ed::Broadcast b = ed::decode_broadcast(bytes);
    ed::encode_broadcast(out, b);
    if (out.size() != size || std::memcmp(out.data(), data, size) != 0) std::abort();
  } catch (const ed::ParseError&) {
  }
  std::span<const std::uint8_t> rest = bytes;
  while (!rest.empty()) {
    const ed::ParsedCommand c = ed::parse_command(rest);
    if (c.status == ed::ParseStatus::need_more) break;
    if (c.consumed == 0 || c.consumed > rest.size()) std::abort();
    if (c.status == ed::ParseStatus::complete && c.command == ed::Command::data) {
      out.clear();
      for (std::size_t k = 0; k < c.point_count; ++k) {
        ed::encode_point(
            out, ed::decode_point(c.points.subspan(k * ed::kPointBytes).first<ed::kPointBytes>()));
      }
      if (out.size() != c.points.size() ||
          (!out.empty() && std::memcmp(out.data(), c.points.data(), out.size()) != 0)) {
        std::abort();
      }
    }
    rest = rest.subspan(c.consumed);
  }
  return 0;
}
