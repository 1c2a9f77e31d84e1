// An ILDA file is either refused with IldaError or read into frames whose points and palette
// re-encode (format 5) and read back to the same points; no other exception, no crash.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <span>

#include "caligo/calligraphic/ilda.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace caligo::calligraphic;
  try {
    IldaFile f = decode_ilda(std::span(data, size), "fuzz.ild");
    std::vector<IldaFrame> five;
    for (IldaFrame fr : f.frames) {
      if (fr.points.empty()) continue;
      fr.format = 5;
      for (IldaPoint& p : fr.points) p.z = 0, p.colour_index = 0;  // not carried by format 5
      fr.name.resize(std::min<std::size_t>(fr.name.size(), 8));
      five.push_back(fr);
    }
    if (five.empty()) return 0;
    const std::vector<std::uint8_t> bytes = encode_ilda(five);
    const IldaFile back = decode_ilda(bytes, "re-encoded");
    if (back.frames.size() != five.size()) std::abort();
    for (std::size_t i = 0; i < five.size(); ++i) {
      if (back.frames[i].points != five[i].points) std::abort();
    }
  } catch (const IldaError&) {
  }
  return 0;
}
