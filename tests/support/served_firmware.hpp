// The projector firmware behind one end of an in-process link, on a thread of its own, until
// stopped; its state is read after the thread has ended. After every batch received (or every
// millisecond) it runs a field's vertical sync: on a clock of a millisecond a batch (the default;
// what the colour session was written with) or on the steady clock. One that does not draw never
// syncs: it answers, but no list it is sent is ever drawn.
#pragma once

#include <atomic>
#include <chrono>
#include <memory>
#include <thread>
#include <vector>

#include "caligo/firmware/projector_firmware.hpp"
#include "caligo/protocol/transport.hpp"

namespace caligo::testing_support {

struct ServedFirmwareOptions {
  bool steady_clock = false;
  bool draws = true;
};

class ServedFirmware {
 public:
  ServedFirmware(std::unique_ptr<protocol::Transport> end, const firmware::FirmwareConfig& config,
                 ServedFirmwareOptions options = {})
      : end_(std::move(end)), fw_(config) {
    thread_ = std::thread([this, options] {
      protocol::FrameReader reader;
      std::vector<std::uint8_t> buf(64 * 1024);
      const auto start = std::chrono::steady_clock::now();
      std::uint64_t now = 0;
      try {
        while (!stop_) {
          const std::size_t n = end_->receive(buf, std::chrono::milliseconds(1));
          now =
              options.steady_clock
                  ? static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                                   std::chrono::steady_clock::now() - start)
                                                   .count())
                  : now + 1000000;
          fw_.receive(reader, std::span(buf.data(), n), now);
          if (options.draws) fw_.vsync(now);
          if (!fw_.replies().empty()) {
            end_->send(fw_.replies());
            fw_.clear_replies();
          }
        }
      } catch (const protocol::TransportError&) {
        // the host closed its end
      }
    });
  }
  ~ServedFirmware() { stop(); }
  ServedFirmware(const ServedFirmware&) = delete;
  ServedFirmware& operator=(const ServedFirmware&) = delete;
  const firmware::ProjectorFirmware& stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
    return fw_;
  }

 private:
  std::unique_ptr<protocol::Transport> end_;
  firmware::ProjectorFirmware fw_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace caligo::testing_support
