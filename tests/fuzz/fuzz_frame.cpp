// The frame decoder on any bytes: a frame, a request for more bytes than it was given, or a
// rejection with a NAK reason — and a decoded frame re-encodes to the same bytes; no crash, no
// read past the end (the fuzzer's ASan build checks that).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <span>
#include <vector>

#include "caligo/protocol/codec.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace caligo::protocol;
  // The input as a stream: decode frames one after another, resyncing past rejected bytes.
  std::span<const std::uint8_t> rest(data, size);
  for (int guard = 0; !rest.empty() && guard < 100000; ++guard) {
    const Decoded d = decode_frame(rest);
    if (d.status == DecodeStatus::need_more) {
      if (d.size <= rest.size()) std::abort();
      break;
    }
    if (d.size == 0 || d.size > rest.size()) std::abort();
    if (d.status == DecodeStatus::frame) {
      const std::vector<std::uint8_t> again =
          encode_frame(d.message, d.header.sequence, d.header.flags);
      if (again.size() != d.size || !std::equal(again.begin(), again.end(), rest.begin())) {
        std::abort();
      }
    }
    rest = rest.subspan(d.size);
  }
  return 0;
}
