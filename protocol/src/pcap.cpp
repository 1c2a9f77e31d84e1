// libpcap file format (the "classic" one, magic 0xa1b2c3d4 written in host order), RFC 791's IPv4
// header with its checksum, RFC 768's UDP header (checksum 0: none, allowed over IPv4).
#include "caligo/protocol/pcap.hpp"

#include <cmath>
#include <stdexcept>
#include <vector>

namespace caligo::protocol {
namespace {

constexpr std::uint32_t kLinkTypeIpv4 = 228;

template <class T>
void put_host(std::ofstream& out, T v) {
  out.write(reinterpret_cast<const char*>(&v), sizeof v);
}

void put_be16(std::vector<std::uint8_t>& b, std::size_t at, std::uint16_t v) {
  b[at] = static_cast<std::uint8_t>(v >> 8);
  b[at + 1] = static_cast<std::uint8_t>(v);
}
void put_be32(std::vector<std::uint8_t>& b, std::size_t at, std::uint32_t v) {
  put_be16(b, at, static_cast<std::uint16_t>(v >> 16));
  put_be16(b, at + 2, static_cast<std::uint16_t>(v));
}

}  // namespace

PcapWriter::PcapWriter(const std::string& path) : out_(path, std::ios::binary), path_(path) {
  if (!out_) throw std::runtime_error("cannot write the capture " + path);
  put_host<std::uint32_t>(out_, 0xa1b2c3d4);  // microsecond timestamps
  put_host<std::uint16_t>(out_, 2);
  put_host<std::uint16_t>(out_, 4);
  put_host<std::int32_t>(out_, 0);       // this zone
  put_host<std::uint32_t>(out_, 0);      // sigfigs
  put_host<std::uint32_t>(out_, 65535);  // snap length
  put_host<std::uint32_t>(out_, kLinkTypeIpv4);
  out_.flush();
}

void PcapWriter::write(double unix_time_s, const UdpEndpoint& from, const UdpEndpoint& to,
                       std::span<const std::uint8_t> payload) {
  if (payload.size() > 65507) throw std::length_error("pcap: a UDP datagram over 65507 bytes");
  const std::size_t total = 20 + 8 + payload.size();
  std::vector<std::uint8_t> p(28, 0);
  p[0] = 0x45;  // IPv4, 5-word header
  put_be16(p, 2, static_cast<std::uint16_t>(total));
  put_be16(p, 4, ip_id_++);
  p[8] = 64;  // TTL
  p[9] = 17;  // UDP
  put_be32(p, 12, from.address);
  put_be32(p, 16, to.address);
  std::uint32_t sum = 0;
  for (std::size_t i = 0; i < 20; i += 2) sum += static_cast<std::uint32_t>(p[i] << 8 | p[i + 1]);
  while (sum >> 16) sum = (sum & 0xffff) + (sum >> 16);
  put_be16(p, 10, static_cast<std::uint16_t>(~sum));
  put_be16(p, 20, from.port);
  put_be16(p, 22, to.port);
  put_be16(p, 24, static_cast<std::uint16_t>(8 + payload.size()));
  const double whole = std::floor(unix_time_s);
  put_host<std::uint32_t>(out_, static_cast<std::uint32_t>(whole));
  put_host<std::uint32_t>(out_, static_cast<std::uint32_t>((unix_time_s - whole) * 1e6));
  put_host<std::uint32_t>(out_, static_cast<std::uint32_t>(total));
  put_host<std::uint32_t>(out_, static_cast<std::uint32_t>(total));
  out_.write(reinterpret_cast<const char*>(p.data()), static_cast<std::streamsize>(p.size()));
  out_.write(reinterpret_cast<const char*>(payload.data()),
             static_cast<std::streamsize>(payload.size()));
  out_.flush();
  if (!out_) throw std::runtime_error("cannot write the capture " + path_);
  ++records_;
}

}  // namespace caligo::protocol
