#include "caligo/protocol/udp.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace caligo::protocol {
namespace {

std::string endpoint_text(const UdpEndpoint& e) {
  return format_ipv4(e.address) + ":" + std::to_string(e.port);
}

sockaddr_in to_sockaddr(const UdpEndpoint& e) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(e.address);
  a.sin_port = htons(e.port);
  return a;
}

}  // namespace

std::uint32_t parse_ipv4(const std::string& text) {
  if (text == "localhost") return 0x7f000001;
  in_addr a{};
  if (inet_pton(AF_INET, text.c_str(), &a) != 1) {
    throw std::invalid_argument("'" + text + "' is not an IPv4 address");
  }
  return ntohl(a.s_addr);
}

std::string format_ipv4(std::uint32_t address) {
  in_addr a{};
  a.s_addr = htonl(address);
  char buf[INET_ADDRSTRLEN] = {};
  inet_ntop(AF_INET, &a, buf, sizeof buf);
  return buf;
}

UdpEndpoint parse_udp_endpoint(const std::string& text, bool allow_any_port) {
  const std::size_t colon = text.rfind(':');
  if (colon == std::string::npos) {
    throw std::invalid_argument("'" + text + "' is not HOST:PORT");
  }
  UdpEndpoint e;
  e.address = parse_ipv4(text.substr(0, colon));
  const std::string port = text.substr(colon + 1);
  std::size_t used = 0;
  long p = 0;
  try {
    p = std::stol(port, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (port.empty() || used != port.size() || p < (allow_any_port ? 0 : 1) || p > 65535) {
    throw std::invalid_argument("'" + text + "': the port must be " +
                                (allow_any_port ? "0..65535" : "1..65535"));
  }
  e.port = static_cast<std::uint16_t>(p);
  return e;
}

UdpSocket::UdpSocket(std::uint32_t address, std::uint16_t port) {
  local_ = {address, port};
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw std::runtime_error(std::string("UDP socket: ") + std::strerror(errno));
  // Room for a few frames of a busy host while a frame is being made.
  const int buffer = 1 << 20;
  ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &buffer, sizeof buffer);
  const sockaddr_in a = to_sockaddr(local_);
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) {
    const int err = errno;
    ::close(fd_);
    throw std::runtime_error("UDP " + endpoint_text(local_) + ": bind: " + std::strerror(err));
  }
  sockaddr_in bound{};
  socklen_t len = sizeof bound;
  ::getsockname(fd_, reinterpret_cast<sockaddr*>(&bound), &len);
  local_.port = ntohs(bound.sin_port);
}

UdpSocket::~UdpSocket() {
  if (fd_ >= 0) ::close(fd_);
}

std::optional<UdpSocket::Received> UdpSocket::receive(std::span<std::uint8_t> out,
                                                      std::chrono::microseconds timeout) {
  pollfd p{fd_, POLLIN, 0};
  const int ms = static_cast<int>((timeout.count() + 999) / 1000);
  const int n = ::poll(&p, 1, ms);
  if (n < 0 && errno != EINTR) {
    throw std::runtime_error("UDP " + endpoint_text(local_) + ": poll: " + std::strerror(errno));
  }
  if (n <= 0) return std::nullopt;
  sockaddr_in from{};
  socklen_t len = sizeof from;
  // MSG_TRUNC: the datagram's whole length, so a cut one is known.
  const ssize_t got =
      ::recvfrom(fd_, out.data(), out.size(), MSG_TRUNC, reinterpret_cast<sockaddr*>(&from), &len);
  if (got < 0) {
    if (errno == EINTR || errno == EAGAIN) return std::nullopt;
    throw std::runtime_error("UDP " + endpoint_text(local_) + ": receive: " + std::strerror(errno));
  }
  Received r;
  r.truncated = static_cast<std::size_t>(got) > out.size();
  r.size = r.truncated ? out.size() : static_cast<std::size_t>(got);
  r.from = {ntohl(from.sin_addr.s_addr), ntohs(from.sin_port)};
  return r;
}

bool UdpSocket::readable() const {
  pollfd p{fd_, POLLIN, 0};
  return ::poll(&p, 1, 0) > 0 && (p.revents & POLLIN) != 0;
}

void UdpSocket::send_to(const UdpEndpoint& to, std::span<const std::uint8_t> bytes) {
  const sockaddr_in a = to_sockaddr(to);
  const ssize_t n =
      ::sendto(fd_, bytes.data(), bytes.size(), 0, reinterpret_cast<const sockaddr*>(&a), sizeof a);
  if (n < 0 || static_cast<std::size_t>(n) != bytes.size()) {
    throw std::runtime_error("UDP send to " + endpoint_text(to) + ": " + std::strerror(errno));
  }
}

}  // namespace caligo::protocol
