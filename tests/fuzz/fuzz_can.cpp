// The CAN decoder on any frame: decoded (and then re-encoding gives the same frame) or refused
// with CanError; no other exception, no crash.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "caligo/protocol/can.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace caligo::protocol;
  can_frame f;
  std::memset(&f, 0, sizeof f);
  std::memcpy(&f, data, std::min(size, sizeof f));
  if (f.can_dlc > 8) return 0;  // what the socket layer refuses before us
  for (int i = f.can_dlc; i < 8; ++i) f.data[i] = 0;
  try {
    const DecodedCan d = decode_can(f);
    can_frame again;
    switch (d.kind) {
      case CanMessage::control:
        again = encode_control(d.node, d.control);
        break;
      case CanMessage::heartbeat:
        again = encode_heartbeat(d.node, d.heartbeat);
        break;
      case CanMessage::status:
        again = encode_status(d.node, d.status);
        break;
    }
    if (again.can_id != (f.can_id & CAN_SFF_MASK) || again.can_dlc != f.can_dlc ||
        std::memcmp(again.data, f.data, 8) != 0) {
      std::abort();
    }
  } catch (const CanError&) {
  }
  return 0;
}
