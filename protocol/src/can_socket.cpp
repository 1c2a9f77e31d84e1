#include "caligo/protocol/can_socket.hpp"

#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace caligo::protocol {
namespace {

std::string system_error(const char* what) {
  return std::string(what) + ": " + std::strerror(errno);
}

}  // namespace

CanSocket::CanSocket(int fd, std::string name)
    : fd_(fd), name_(std::move(name)), start_(std::chrono::steady_clock::now()) {}

CanSocket CanSocket::open(const std::string& interface) {
  if (interface.empty() || interface.size() >= IFNAMSIZ) {
    throw CanError("SocketCAN: interface name must be 1.." + std::to_string(IFNAMSIZ - 1) +
                   " characters");
  }
  const int fd = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
  if (fd < 0) {
    if (errno == EAFNOSUPPORT || errno == EPROTONOSUPPORT) {
      throw CanError("SocketCAN: cannot open " + interface + ": this kernel has no CAN support (" +
                     system_error("socket(PF_CAN)") +
                     "); load the can and can_raw modules, or use another transport");
    }
    throw CanError("SocketCAN: cannot open " + interface + ": " + system_error("socket(PF_CAN)"));
  }
  ifreq ifr;
  std::memset(&ifr, 0, sizeof ifr);
  std::memcpy(ifr.ifr_name, interface.data(), interface.size());
  if (::ioctl(fd, SIOCGIFINDEX, &ifr) < 0) {
    const std::string why = system_error("SIOCGIFINDEX");
    ::close(fd);
    throw CanError("SocketCAN: no CAN interface named " + interface + " (" + why + ")");
  }
  sockaddr_can addr;
  std::memset(&addr, 0, sizeof addr);
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifr.ifr_ifindex;
  if (::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) < 0) {
    const std::string why = system_error("bind");
    ::close(fd);
    throw CanError("SocketCAN: cannot bind to " + interface + " (" + why + ")");
  }
  return CanSocket(fd, interface);
}

CanSocket CanSocket::adopt(int fd, std::string name) {
  if (fd < 0) throw CanError("SocketCAN: not a file descriptor");
  return CanSocket(fd, std::move(name));
}

CanSocket::CanSocket(CanSocket&& o) noexcept
    : fd_(o.fd_), name_(std::move(o.name_)), log_(o.log_), start_(o.start_) {
  o.fd_ = -1;
}

CanSocket& CanSocket::operator=(CanSocket&& o) noexcept {
  if (this != &o) {
    close();
    fd_ = o.fd_, name_ = std::move(o.name_), log_ = o.log_, start_ = o.start_;
    o.fd_ = -1;
  }
  return *this;
}

CanSocket::~CanSocket() {
  close();
}

void CanSocket::close() {
  if (fd_ >= 0) ::close(fd_), fd_ = -1;
}

void CanSocket::log(const can_frame& f) {
  if (log_ == nullptr) return;
  const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  write_candump_line(*log_, t, name_, f);
}

void CanSocket::send(const can_frame& f) {
  if (fd_ < 0) throw CanError("SocketCAN " + name_ + ": closed");
  if (f.can_dlc > CAN_MAX_DLEN)
    throw CanError("SocketCAN: a classic frame carries at most 8 bytes");
  const ssize_t n = ::send(fd_, &f, sizeof f, MSG_NOSIGNAL);
  if (n != static_cast<ssize_t>(sizeof f)) {
    throw CanError("SocketCAN " + name_ + ": " + (n < 0 ? system_error("send") : "short write"));
  }
  log(f);
}

std::optional<can_frame> CanSocket::receive(std::chrono::milliseconds timeout) {
  if (fd_ < 0) throw CanError("SocketCAN " + name_ + ": closed");
  pollfd p{fd_, POLLIN, 0};
  const int r = ::poll(&p, 1, static_cast<int>(timeout.count()));
  if (r < 0) throw CanError("SocketCAN " + name_ + ": " + system_error("poll"));
  if (r == 0) return std::nullopt;
  // Room for a CAN FD frame, so that one is seen as what it is rather than cut to size.
  alignas(can_frame) unsigned char buf[sizeof(canfd_frame)];
  const ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
  if (n < 0) throw CanError("SocketCAN " + name_ + ": " + system_error("recv"));
  if (n == 0) throw CanError("SocketCAN " + name_ + ": the peer closed the connection");
  if (n != static_cast<ssize_t>(sizeof(can_frame))) {
    throw CanError("SocketCAN " + name_ + ": received " + std::to_string(n) +
                   " bytes, not a classic can_frame (16)");
  }
  can_frame f;
  std::memcpy(&f, buf, sizeof f);
  if (f.can_dlc > CAN_MAX_DLEN) throw CanError("SocketCAN " + name_ + ": length code over 8");
  log(f);
  return f;
}

}  // namespace caligo::protocol
