// A UDP socket for CIGI: bound to one IPv4 address and port, datagrams received with a timeout
// and their sender, sent to any endpoint. Errors name the address.
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>

namespace caligo::protocol {

struct UdpEndpoint {
  std::uint32_t address = 0x7f000001;  // IPv4, host order (127.0.0.1)
  std::uint16_t port = 0;
  bool operator==(const UdpEndpoint&) const = default;
};

// "127.0.0.1" to an address (host order); std::invalid_argument naming the text.
std::uint32_t parse_ipv4(const std::string& text);
std::string format_ipv4(std::uint32_t address);
// "HOST:PORT" with a dotted IPv4 host ("localhost" reads as 127.0.0.1) and a port 1..65535 (or
// 0, any free port, when `allow_any_port`: an address to bind).
UdpEndpoint parse_udp_endpoint(const std::string& text, bool allow_any_port = false);
// 127.0.0.0/8.
inline bool is_loopback(std::uint32_t address) {
  return (address >> 24) == 127;
}

class UdpSocket {
 public:
  // Binds `address:port` (port 0: any free one). std::runtime_error naming the endpoint.
  UdpSocket(std::uint32_t address, std::uint16_t port);
  ~UdpSocket();
  UdpSocket(const UdpSocket&) = delete;
  UdpSocket& operator=(const UdpSocket&) = delete;

  // The next datagram into `out` (cut to out.size()), waiting at most `timeout`; nullopt on
  // timeout. `truncated` says a datagram was longer than `out`.
  struct Received {
    std::size_t size = 0;
    UdpEndpoint from;
    bool truncated = false;
  };
  std::optional<Received> receive(std::span<std::uint8_t> out, std::chrono::microseconds timeout);
  // Whether a datagram is waiting (receive would not wait).
  [[nodiscard]] bool readable() const;
  // Sends one datagram; std::runtime_error when the system refuses it.
  void send_to(const UdpEndpoint& to, std::span<const std::uint8_t> bytes);
  [[nodiscard]] UdpEndpoint local() const { return local_; }

 private:
  int fd_ = -1;
  UdpEndpoint local_;
};

}  // namespace caligo::protocol
