// The transports that carry protocol frames (protocol/SPEC.md): one small interface — send,
// receive with a timeout, close — over a byte stream (TCP, Unix socket), an in-process pipe for
// unit tests, and USB bulk transfers (usb_transport.hpp). FrameReader turns received bytes into
// frames.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "caligo/protocol/codec.hpp"

namespace caligo::protocol {

class TransportError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Transport {
 public:
  virtual ~Transport() = default;
  // Sends all of `bytes` (whole frames); TransportError on failure or a closed peer.
  virtual void send(std::span<const std::uint8_t> bytes) = 0;
  // Receives what is there, up to out.size() bytes, waiting at most `timeout` for the first;
  // 0 on timeout. TransportError when the peer has closed or the link failed.
  virtual std::size_t receive(std::span<std::uint8_t> out, std::chrono::milliseconds timeout) = 0;
  virtual void close() = 0;
  [[nodiscard]] virtual std::string name() const = 0;
};

// A connected stream socket (TCP or Unix).
class StreamTransport final : public Transport {
 public:
  static std::unique_ptr<StreamTransport> connect_tcp(const std::string& host, int port);
  static std::unique_ptr<StreamTransport> connect_unix(const std::string& path);
  static std::unique_ptr<StreamTransport> adopt(int fd, std::string name);
  ~StreamTransport() override;
  void send(std::span<const std::uint8_t> bytes) override;
  std::size_t receive(std::span<std::uint8_t> out, std::chrono::milliseconds timeout) override;
  void close() override;
  [[nodiscard]] std::string name() const override { return name_; }

 private:
  StreamTransport(int fd, std::string name) : fd_(fd), name_(std::move(name)) {}
  int fd_;
  std::string name_;
};

// A listening socket: TCP on an address (loopback unless told otherwise) or a Unix path.
class StreamListener {
 public:
  // port 0 picks a free port (port() tells which).
  static StreamListener tcp(const std::string& address, int port);
  StreamListener(StreamListener&&) noexcept;
  StreamListener& operator=(StreamListener&&) = delete;
  ~StreamListener();
  // The next connection, or nullptr when none came within `timeout`.
  std::unique_ptr<StreamTransport> accept(std::chrono::milliseconds timeout);
  [[nodiscard]] int port() const { return port_; }

 private:
  StreamListener(int fd, int port) : fd_(fd), port_(port) {}
  int fd_;
  int port_;
};

// Two connected in-process ends, for unit tests: bytes sent on one are received on the other.
std::pair<std::unique_ptr<Transport>, std::unique_ptr<Transport>> in_process_pair();

// Frames out of a byte stream: feed what a transport received, take the frames. Bytes that are
// not a valid frame are skipped to the next magic (counted, with the NAK reason of the last);
// holds at most one maximal frame, allocated when made.
class FrameReader {
 public:
  FrameReader();
  // Appends bytes; TransportError if more than a maximal frame is pending (cannot happen when
  // frames are taken as they come).
  void feed(std::span<const std::uint8_t> bytes);
  // The next complete frame, or nullopt. The frame's views (a chunk's points) stay valid until
  // the next call to next() or feed().
  std::optional<Decoded> next();
  // The same, but a rejected frame is returned too, in its place in the stream (its status says
  // why; counted in rejected() as next() counts it): a receiver that NAKs each one with its own
  // reason, in order.
  std::optional<Decoded> next_or_rejection();
  // The stream went quiet in the middle of a frame (its length may have been corrupted): drop
  // what is pending up to the next magic. Returns whether anything was dropped.
  bool drop_partial();
  [[nodiscard]] std::size_t pending() const { return end_ - begin_; }
  [[nodiscard]] std::size_t rejected() const { return rejected_; }
  [[nodiscard]] const Decoded& last_rejection() const { return last_bad_; }

 private:
  std::vector<std::uint8_t> buf_;
  std::size_t begin_ = 0, end_ = 0;
  std::size_t rejected_ = 0;
  Decoded last_bad_;
};

}  // namespace caligo::protocol
