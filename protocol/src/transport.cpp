#include "caligo/protocol/transport.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace caligo::protocol {
namespace {

std::string why(const char* what) {
  return std::string(what) + ": " + std::strerror(errno);
}

bool wait_readable(int fd, std::chrono::milliseconds timeout) {
  pollfd p{fd, POLLIN, 0};
  for (;;) {
    const int r = ::poll(&p, 1, static_cast<int>(timeout.count()));
    if (r >= 0) return r > 0;
    if (errno != EINTR) throw TransportError(why("poll"));
  }
}

}  // namespace

std::unique_ptr<StreamTransport> StreamTransport::connect_tcp(const std::string& host, int port) {
  if (port < 1 || port > 65535) throw TransportError("TCP: port must lie in 1..65535");
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  if (::inet_pton(AF_INET, host.c_str(), &a.sin_addr) != 1) {
    throw TransportError("TCP: '" + host + "' is not an IPv4 address");
  }
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) throw TransportError("TCP: " + why("socket"));
  if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) < 0) {
    const std::string w = why("connect");
    ::close(fd);
    throw TransportError("TCP " + host + ":" + std::to_string(port) + ": " + w);
  }
  const int one = 1;
  ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);  // frames go out at once
  return adopt(fd, "tcp://" + host + ":" + std::to_string(port));
}

std::unique_ptr<StreamTransport> StreamTransport::connect_unix(const std::string& path) {
  sockaddr_un a{};
  a.sun_family = AF_UNIX;
  if (path.empty() || path.size() >= sizeof a.sun_path) {
    throw TransportError("Unix socket: path must be 1.." + std::to_string(sizeof a.sun_path - 1) +
                         " characters");
  }
  std::memcpy(a.sun_path, path.data(), path.size());
  const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) throw TransportError("Unix socket: " + why("socket"));
  if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) < 0) {
    const std::string w = why("connect");
    ::close(fd);
    throw TransportError("Unix socket " + path + ": " + w);
  }
  return adopt(fd, "unix:" + path);
}

std::unique_ptr<StreamTransport> StreamTransport::adopt(int fd, std::string name) {
  if (fd < 0) throw TransportError("stream: not a file descriptor");
  return std::unique_ptr<StreamTransport>(new StreamTransport(fd, std::move(name)));
}

StreamTransport::~StreamTransport() {
  close();
}

void StreamTransport::close() {
  if (fd_ >= 0) ::close(fd_), fd_ = -1;
}

void StreamTransport::send(std::span<const std::uint8_t> bytes) {
  if (fd_ < 0) throw TransportError(name_ + ": closed");
  while (!bytes.empty()) {
    const ssize_t n = ::send(fd_, bytes.data(), bytes.size(), MSG_NOSIGNAL);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw TransportError(name_ + ": " + why("send"));
    }
    bytes = bytes.subspan(static_cast<std::size_t>(n));
  }
}

std::size_t StreamTransport::receive(std::span<std::uint8_t> out,
                                     std::chrono::milliseconds timeout) {
  if (fd_ < 0) throw TransportError(name_ + ": closed");
  if (!wait_readable(fd_, timeout)) return 0;
  for (;;) {
    const ssize_t n = ::recv(fd_, out.data(), out.size(), 0);
    if (n > 0) return static_cast<std::size_t>(n);
    if (n == 0) throw TransportError(name_ + ": the peer closed the connection");
    if (errno != EINTR) throw TransportError(name_ + ": " + why("recv"));
  }
}

StreamListener StreamListener::tcp(const std::string& address, int port) {
  if (port < 0 || port > 65535) throw TransportError("TCP listen: port must lie in 0..65535");
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  if (::inet_pton(AF_INET, address.c_str(), &a.sin_addr) != 1) {
    throw TransportError("TCP listen: '" + address + "' is not an IPv4 address");
  }
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) throw TransportError("TCP listen: " + why("socket"));
  const int one = 1;
  ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  if (::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) < 0 || ::listen(fd, 4) < 0) {
    const std::string w = why("bind/listen");
    ::close(fd);
    throw TransportError("TCP listen " + address + ":" + std::to_string(port) + ": " + w);
  }
  socklen_t len = sizeof a;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  return StreamListener(fd, ntohs(a.sin_port));
}

StreamListener::StreamListener(StreamListener&& o) noexcept : fd_(o.fd_), port_(o.port_) {
  o.fd_ = -1;
}

StreamListener::~StreamListener() {
  if (fd_ >= 0) ::close(fd_);
}

std::unique_ptr<StreamTransport> StreamListener::accept(std::chrono::milliseconds timeout) {
  if (!wait_readable(fd_, timeout)) return nullptr;
  sockaddr_in peer{};
  socklen_t len = sizeof peer;
  const int fd = ::accept4(fd_, reinterpret_cast<sockaddr*>(&peer), &len, SOCK_CLOEXEC);
  if (fd < 0) throw TransportError("TCP accept: " + why("accept"));
  const int one = 1;
  ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  char host[INET_ADDRSTRLEN] = "?";
  ::inet_ntop(AF_INET, &peer.sin_addr, host, sizeof host);
  return StreamTransport::adopt(
      fd, std::string("tcp://") + host + ":" + std::to_string(ntohs(peer.sin_port)));
}

namespace {

struct Pipe {
  std::mutex m;
  std::condition_variable cv;
  std::deque<std::uint8_t> bytes;
  bool closed = false;
};

class InProcessEnd final : public Transport {
 public:
  InProcessEnd(std::shared_ptr<Pipe> in, std::shared_ptr<Pipe> out, std::string name)
      : in_(std::move(in)), out_(std::move(out)), name_(std::move(name)) {}
  ~InProcessEnd() override { close(); }
  void send(std::span<const std::uint8_t> bytes) override {
    std::lock_guard lock(out_->m);
    if (out_->closed) throw TransportError(name_ + ": the peer closed the connection");
    out_->bytes.insert(out_->bytes.end(), bytes.begin(), bytes.end());
    out_->cv.notify_all();
  }
  std::size_t receive(std::span<std::uint8_t> out, std::chrono::milliseconds timeout) override {
    std::unique_lock lock(in_->m);
    if (!in_->cv.wait_for(lock, timeout, [&] { return !in_->bytes.empty() || in_->closed; })) {
      return 0;
    }
    if (in_->bytes.empty()) throw TransportError(name_ + ": the peer closed the connection");
    const std::size_t n = std::min(out.size(), in_->bytes.size());
    std::copy_n(in_->bytes.begin(), n, out.begin());
    in_->bytes.erase(in_->bytes.begin(), in_->bytes.begin() + static_cast<std::ptrdiff_t>(n));
    return n;
  }
  void close() override {
    for (const auto& p : {in_, out_}) {
      std::lock_guard lock(p->m);
      p->closed = true;
      p->cv.notify_all();
    }
  }
  [[nodiscard]] std::string name() const override { return name_; }

 private:
  std::shared_ptr<Pipe> in_, out_;
  std::string name_;
};

}  // namespace

std::pair<std::unique_ptr<Transport>, std::unique_ptr<Transport>> in_process_pair() {
  auto a = std::make_shared<Pipe>(), b = std::make_shared<Pipe>();
  return {std::make_unique<InProcessEnd>(a, b, "in-process:host"),
          std::make_unique<InProcessEnd>(b, a, "in-process:projector")};
}

FrameReader::FrameReader() : buf_(2 * (kHeaderSize + kMaxPayload + kTrailerSize)) {}

void FrameReader::feed(std::span<const std::uint8_t> bytes) {
  if (bytes.empty()) return;  // (an empty span's data() may be null: no memcpy from it)
  if (begin_ > 0 && end_ + bytes.size() > buf_.size()) {  // move what is left to the front
    std::memmove(buf_.data(), buf_.data() + begin_, end_ - begin_);
    end_ -= begin_, begin_ = 0;
  }
  if (end_ + bytes.size() > buf_.size()) {
    throw TransportError("frame reader: more than a maximal frame pending");
  }
  std::memcpy(buf_.data() + end_, bytes.data(), bytes.size());
  end_ += bytes.size();
}

bool FrameReader::drop_partial() {
  if (begin_ == end_) return false;
  const std::span<const std::uint8_t> rest(buf_.data() + begin_, end_ - begin_);
  begin_ += std::max<std::size_t>(1, resync_offset(rest));
  ++rejected_;
  last_bad_ = Decoded{};
  last_bad_.reason = NakReason::bad_length;
  if (begin_ >= end_) begin_ = end_ = 0;
  return true;
}

std::optional<Decoded> FrameReader::next_or_rejection() {
  if (begin_ >= end_) {
    begin_ = end_ = 0;  // (the views of a frame returned last stay valid: nothing is moved)
    return std::nullopt;
  }
  const Decoded d = decode_frame(std::span(buf_.data() + begin_, end_ - begin_));
  if (d.status == DecodeStatus::need_more) return std::nullopt;
  begin_ += d.size;
  if (d.status != DecodeStatus::frame) {
    ++rejected_;
    last_bad_ = d;
  }
  return d;
}

std::optional<Decoded> FrameReader::next() {
  while (std::optional<Decoded> d = next_or_rejection()) {
    if (d->status == DecodeStatus::frame) return d;
  }
  return std::nullopt;
}

}  // namespace caligo::protocol
