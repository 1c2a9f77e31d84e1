// The frame loop's sending: while it waits to see one projector's last list drawn, the others
// are still heard. Three projectors on in-process links, on the steady clock: the first draws,
// the other two never do (every wait on them runs its full 50 ms). Waiting on each in turn left
// the first unheard for two waits, 100 ms — its watchdog's limit — and blanked it again and again
// (seen in CI under load, a run at 6.7 frames/s); heard before each wait, it never blanks.
#include "caligo/host/frame_loop.hpp"

#include <chrono>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "../support/served_firmware.hpp"

namespace caligo::host {
namespace {

using namespace std::chrono_literals;
using testing_support::ServedFirmware;

TEST(FrameLoopSend, NoProjectorGoesUnheardWhileAnotherIsWaitedOn) {
  std::vector<std::unique_ptr<ServedFirmware>> served;
  std::vector<std::unique_ptr<FieldLink>> links;
  for (int k = 0; k < 3; ++k) {
    auto [host_end, projector_end] = protocol::in_process_pair();
    testing_support::ServedFirmwareOptions o;
    o.steady_clock = true;
    o.draws = k == 0;
    served.push_back(
        std::make_unique<ServedFirmware>(std::move(projector_end), firmware::FirmwareConfig{}, o));
    links.push_back(std::make_unique<ProjectorLink>(std::move(host_end)));
  }
  HostFrame frame;
  frame.channels.resize(3);
  for (HostChannel& c : frame.channels) c.display_list = {{100, 200, 1000, false}};
  for (int f = 0; f < 12; ++f) send_fields(links, frame, 50ms);
  const firmware::ProjectorFirmware& fw = served[0]->stop();
  EXPECT_EQ(fw.status().watchdog_blanks, 0u);
  EXPECT_GE(links[0]->stats().drawn, 10u);
  for (auto& s : served) s->stop();
}

}  // namespace
}  // namespace caligo::host
