// The Helios parsers on any bytes: an answer (interrupt IN packet) is refused with ParseError or
// decodes to fields that encode back to its bytes (a name to its NUL); a frame (bulk OUT
// transfer, what the emulated DAC parses) is refused or re-encodes to exactly its bytes; and the
// emulated DAC takes any frame and control bytes without a crash, its status always answerable.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <span>
#include <vector>

#include "caligo/firmware/helios_dac.hpp"
#include "caligo/protocol/helios.hpp"

namespace hx = caligo::protocol::helios;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> bytes(data, size);
  std::vector<std::uint8_t> out;
  try {
    const hx::ControlAnswer a = hx::decode_answer(bytes);
    hx::encode_answer(out, a);
    // Status and version re-encode to their first bytes; a name to its 32-byte packet.
    const std::size_t n = a.control == hx::Control::name ? 1 + a.name.size() : out.size();
    if (n > size || n > out.size() || std::memcmp(out.data(), data, n) != 0) std::abort();
  } catch (const hx::ParseError&) {
  }
  out.clear();
  try {
    const hx::Frame f = hx::decode_frame(bytes);
    hx::encode_frame(out, f.points, f.point_rate, f.flags);
    if (out.size() != size || std::memcmp(out.data(), data, size) != 0) std::abort();
  } catch (const hx::ParseError&) {
  }
  caligo::firmware::HeliosDac dac;
  dac.frame(bytes);
  if (size > 0) (void)dac.control(bytes.first(size < 2 ? size : 2));
  dac.play(0.01, [](const hx::Point&) {});
  const std::uint8_t status[2] = {0x03, 0};
  const auto answer = dac.control(status);
  if (!answer || answer->size() != 2 || (*answer)[0] != 0x83) std::abort();
  return 0;
}
