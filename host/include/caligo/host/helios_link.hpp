// The host's side of a Helios laser DAC (docs/helios.md): each committed display list becomes
// the DAC's points for one field (calligraphic/dac.hpp, 8 bits a laser, at most 4095 points) in
// one frame, written when the DAC's status says its buffer is free. The DAC loops the frame it
// plays until the next, buffered, takes over at the end of a pass: nothing to keep fed, so no
// thread — the link polls the status (interrupt OUT 0x03, answer on interrupt IN) while it waits.
//
// Accounting: a list is `acked` when its frame's bulk transfer has completed, `drawn` when the
// status next says ready (the frame has left the buffer for the beam, where it plays a whole
// pass at least), `lost` when replaced before it was written. A libusb failure (the DAC
// unplugged: LIBUSB_ERROR_NO_DEVICE) or an answer that does not parse fails the link with its
// reason; the frame loop goes on without it.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "caligo/calligraphic/dac.hpp"
#include "caligo/host/field_link.hpp"
#include "caligo/protocol/helios.hpp"
#include "caligo/protocol/usb_transport.hpp"

namespace caligo::host {

struct HeliosCounts {
  std::uint64_t frames_sent = 0, status_polls = 0, busy_polls = 0;  // busy: the buffer full
  std::size_t field_points = 0, lights_cut = 0;                     // of the last field
  std::uint16_t point_rate = 0;
  double worst_energy_error = 0.0;
};

// A DAC point in a Helios's units and back (one home for the mapping): the signed 16-bit
// position to 12 bits, (v + 32768) >> 4, each drive to its top 8 bits (its level: dac.hpp); back,
// the 12-bit position to the middle of its 16-bit cell and the 8-bit drive times 257.
protocol::helios::Point to_helios(const calligraphic::DacPoint& p);
calligraphic::DacPoint from_helios(const protocol::helios::Point& p);

class HeliosLink final : public FieldLink {
 public:
  // LinkError when the model's field has more points than a frame holds (4095) or a point rate
  // outside 7..65535 points/s.
  HeliosLink(std::unique_ptr<protocol::HeliosUsb> dac, const calligraphic::DacModel& model,
             const calligraphic::CalligraphicProjector& projector);
  ~HeliosLink() override;

  std::uint32_t commit(std::span<const protocol::WirePoint> points) override;
  void poll(std::chrono::milliseconds timeout) override;
  bool wait_drawn(std::uint32_t id, std::chrono::milliseconds limit) override;
  // Only `blank`: 1 stops the DAC's output (control 0x01), 0 writes the last frame again.
  void set_parameter(protocol::Parameter parameter, std::int32_t value,
                     std::chrono::milliseconds limit = std::chrono::milliseconds(200)) override;
  // Waits up to `limit` for the newest list drawn, then stops the DAC and closes it.
  void finish(std::chrono::milliseconds limit) override;

  [[nodiscard]] LinkStats stats() const override { return stats_; }
  [[nodiscard]] std::uint32_t newest() const override { return newest_; }
  [[nodiscard]] std::string name() const override { return name_; }
  [[nodiscard]] std::optional<std::string> failure() const override { return failure_; }
  [[nodiscard]] std::vector<DeviceCount> device_counts() const override;
  [[nodiscard]] const HeliosCounts& counts() const { return counts_; }

  // The frame a list's DAC points make (exposed for tests: the exact bytes on the wire), through
  // `points_scratch` (kept by the caller: a field allocates nothing once the vectors have grown).
  static void encode(std::span<const calligraphic::DacPoint> points, std::uint16_t point_rate,
                     std::vector<protocol::helios::Point>& points_scratch,
                     std::vector<std::uint8_t>& out);

 private:
  // One status poll; writes the pending frame when ready. False when the link failed.
  bool step();
  void fail(const std::string& why);

  std::unique_ptr<protocol::HeliosUsb> dac_;
  std::string name_;
  calligraphic::DacFieldConverter converter_;
  std::uint16_t rate_ = 0;
  std::vector<calligraphic::DacPoint> scratch_;
  std::vector<protocol::helios::Point> helios_points_;
  std::vector<std::uint8_t> pending_, last_;  // frames' bytes
  std::uint32_t pending_id_ = 0, written_id_ = 0, drawn_through_ = 0;
  std::uint32_t newest_ = 0;
  bool blanked_ = false;
  std::optional<std::string> failure_;
  LinkStats stats_;
  HeliosCounts counts_;
};

}  // namespace caligo::host
