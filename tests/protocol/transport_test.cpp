#include "caligo/protocol/transport.hpp"

#include <sys/socket.h>

#include <thread>

#include <gtest/gtest.h>

namespace caligo::protocol {
namespace {

using namespace std::chrono_literals;

std::vector<std::uint8_t> some_frames() {
  std::vector<std::uint8_t> out;
  for (std::uint32_t k = 0; k < 20; ++k) {
    const auto f = encode_frame(Heartbeat{k * 1000ull}, k);
    out.insert(out.end(), f.begin(), f.end());
  }
  return out;
}

// Frames out of a stream however it is cut, with junk between them skipped.
TEST(FrameReader, ReassemblesFramesCutAnywhere) {
  std::vector<std::uint8_t> stream = some_frames();
  stream.insert(stream.begin() + 28, {'j', 'u', 'n', 'k'});  // after the first frame
  for (std::size_t piece : {1u, 3u, 7u, 64u, 1000u}) {
    FrameReader r;
    std::vector<std::uint64_t> clocks;
    for (std::size_t i = 0; i < stream.size(); i += piece) {
      r.feed(std::span(stream).subspan(i, std::min(piece, stream.size() - i)));
      while (auto d = r.next()) clocks.push_back(std::get<Heartbeat>(d->message).clock_ns);
    }
    ASSERT_EQ(clocks.size(), 20u) << piece;
    for (std::uint64_t k = 0; k < 20; ++k) EXPECT_EQ(clocks[k], k * 1000);
    EXPECT_GE(r.rejected(), 1u);  // once per junk run seen (bytes arriving one by one: each)
    EXPECT_LE(r.rejected(), 4u);
    EXPECT_EQ(r.last_rejection().reason, NakReason::bad_magic);
  }
  // A frame whose length was corrupted waits for bytes that never come; the quiet link drops it
  // and the frames behind it are found.
  std::vector<std::uint8_t> lying = some_frames();
  lying[14] = 0x01;  // claims 65544 bytes... over the limit: rejected at once
  FrameReader r;
  r.feed(lying);
  int n = 0;
  while (r.next()) ++n;
  EXPECT_EQ(n, 19);
  lying = some_frames();
  lying[13] = 0x10;  // claims 4104 bytes: waits
  FrameReader r2;
  r2.feed(lying);
  EXPECT_FALSE(r2.next());
  EXPECT_TRUE(r2.drop_partial());
  n = 0;
  while (r2.next()) ++n;
  EXPECT_EQ(n, 19);
}

void exchange(Transport& a, Transport& b) {
  const std::vector<std::uint8_t> frames = some_frames();
  a.send(frames);
  std::vector<std::uint8_t> got;
  std::uint8_t buf[97];  // an odd size: frames arrive cut
  while (got.size() < frames.size()) {
    const std::size_t n = b.receive(buf, 1000ms);
    ASSERT_GT(n, 0u) << "timed out";
    got.insert(got.end(), buf, buf + n);
  }
  EXPECT_EQ(got, frames);
  EXPECT_EQ(b.receive(buf, 10ms), 0u);  // nothing more: a timeout, not an error
}

TEST(Transport, InProcessPair) {
  auto [host, projector] = in_process_pair();
  exchange(*host, *projector);
  exchange(*projector, *host);
  projector->close();
  std::uint8_t buf[8];
  EXPECT_THROW((void)host->receive(buf, 10ms), TransportError);
  EXPECT_THROW(host->send(some_frames()), TransportError);
}

TEST(Transport, TcpLoopback) {
  StreamListener listener = StreamListener::tcp("127.0.0.1", 0);
  ASSERT_GT(listener.port(), 0);
  std::unique_ptr<StreamTransport> server;
  std::thread accept([&] { server = listener.accept(2000ms); });
  auto client = StreamTransport::connect_tcp("127.0.0.1", listener.port());
  accept.join();
  ASSERT_TRUE(server);
  exchange(*client, *server);
  exchange(*server, *client);
  EXPECT_NE(client->name().find("tcp://127.0.0.1:"), std::string::npos);
  server->close();
  std::uint8_t buf[8];
  EXPECT_THROW((void)client->receive(buf, 1000ms), TransportError);
  EXPECT_FALSE(listener.accept(10ms));
}

TEST(Transport, UnixStreamAndErrorsNameTheEndpoint) {
  int fds[2];
  ASSERT_EQ(::socketpair(AF_UNIX, SOCK_STREAM, 0, fds), 0);
  auto a = StreamTransport::adopt(fds[0], "unix:a");
  auto b = StreamTransport::adopt(fds[1], "unix:b");
  exchange(*a, *b);
  try {
    (void)StreamTransport::connect_tcp("127.0.0.1", 1);  // nothing listens on port 1
    ADD_FAILURE();
  } catch (const TransportError& e) {
    EXPECT_NE(std::string(e.what()).find("TCP 127.0.0.1:1: connect:"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW((void)StreamTransport::connect_tcp("not-an-address", 80), TransportError);
  EXPECT_THROW((void)StreamTransport::connect_unix("/nonexistent/caligo.sock"), TransportError);
  EXPECT_THROW((void)StreamListener::tcp("127.0.0.1", 70000), TransportError);
}

}  // namespace
}  // namespace caligo::protocol
