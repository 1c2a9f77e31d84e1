// The CIGI 3.3 decoder on any datagram: it decodes or refuses with an offset inside the datagram,
// never reading past its end (the fuzzer's ASan build checks that); what it decodes, encoded
// again in the datagram's byte order, decodes to the same packets.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <span>
#include <vector>

#include "caligo/protocol/cigi.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace caligo::protocol::cigi;
  DecodedMessage m;
  const DecodeResult r = decode(std::span<const std::uint8_t>(data, size), m);
  if (!r.ok) {
    if (size > 0 && r.offset >= size) std::abort();
    return 0;
  }
  const std::vector<std::uint8_t> again = encode(m.packets, m.order);
  DecodedMessage back;
  if (!decode(again, back).ok || back.packets != m.packets || back.order != m.order) {
    std::abort();
  }
  return 0;
}
