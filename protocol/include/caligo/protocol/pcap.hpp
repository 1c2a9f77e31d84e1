// A libpcap capture file of UDP datagrams (the classic format: 24-byte file header, 16-byte record
// headers, link type 228 = raw IPv4), so Wireshark's dissectors can read what caligo sent and
// received: `caligo ig --capture`, and the tests that check the CIGI bytes with tshark.
#pragma once

#include <cstdint>
#include <fstream>
#include <span>
#include <string>

#include "caligo/protocol/udp.hpp"

namespace caligo::protocol {

class PcapWriter {
 public:
  // std::runtime_error naming the file when it cannot be written.
  explicit PcapWriter(const std::string& path);
  // One datagram from `from` to `to` at `unix_time_s` (microsecond resolution). Datagrams over
  // 65 507 bytes (no IPv4 packet holds them) are refused with std::length_error.
  void write(double unix_time_s, const UdpEndpoint& from, const UdpEndpoint& to,
             std::span<const std::uint8_t> payload);
  [[nodiscard]] std::uint64_t records() const { return records_; }

 private:
  std::ofstream out_;
  std::string path_;
  std::uint64_t records_ = 0;
  std::uint16_t ip_id_ = 0;
};

}  // namespace caligo::protocol
