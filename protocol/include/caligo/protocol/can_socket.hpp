// A SocketCAN endpoint: a PF_CAN/CAN_RAW socket bound to an interface, or any file descriptor
// handed in that carries whole struct can_frame datagrams — a socketpair(AF_UNIX,
// SOCK_SEQPACKET) in the tests, the same bytes a CAN_RAW socket reads and writes.
#pragma once

#include <linux/can.h>

#include <chrono>
#include <optional>
#include <ostream>
#include <string>

#include "caligo/protocol/can.hpp"

namespace caligo::protocol {

class CanSocket {
 public:
  // Opens and binds a CAN_RAW socket on `interface` ("can0", "vcan0"). CanError naming the
  // interface and the system's reason: on a kernel without CAN, that it has no CAN support.
  static CanSocket open(const std::string& interface);
  // Takes ownership of `fd`.
  static CanSocket adopt(int fd, std::string name = "fd");

  CanSocket(CanSocket&& other) noexcept;
  CanSocket& operator=(CanSocket&& other) noexcept;
  CanSocket(const CanSocket&) = delete;
  CanSocket& operator=(const CanSocket&) = delete;
  ~CanSocket();

  void send(const can_frame& f);  // CanError on failure
  // The next frame, or nullopt when none came within `timeout`. CanError for a datagram that is
  // not a can_frame (wrong size) or a closed peer.
  std::optional<can_frame> receive(std::chrono::milliseconds timeout);
  void close();

  // Every frame sent or received is written to `log` in candump format (nullptr: none), with
  // seconds since this socket was made.
  void set_log(std::ostream* log) { log_ = log; }
  [[nodiscard]] const std::string& name() const { return name_; }

 private:
  CanSocket(int fd, std::string name);
  void log(const can_frame& f);
  int fd_ = -1;
  std::string name_;
  std::ostream* log_ = nullptr;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace caligo::protocol
