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
#include "caligo/core/conditions.hpp"
#include "caligo/host/projector_link.hpp"
#include "caligo/raster/display.hpp"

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

// `caligo send`: one channel's lists from a fixed eye, each drawn by the projector on that
// channel's link; the points a list carries are the host frame's display list for the channel.
TEST(SendFromFixedEye, EachFieldOfTheChannelIsDrawnOnItsLink) {
  const Scene scene = default_scene();
  const IcaoThreshold icao;
  ConditionInputs in;
  in.rvr = feet(1200.0);
  const Conditions c = resolve_conditions(scene, icao, in);
  const EyePoint eye = eye_on_approach(scene.runway_ends[0], Metres(500.0));
  const raster::DisplayProfile display = raster::default_display();
  const HybridHost host(scene, raster::display_channels(display, 3), display,
                        calligraphic::default_projector(), icao);
  auto [host_end, projector_end] = protocol::in_process_pair();
  testing_support::ServedFirmwareOptions o;
  o.steady_clock = true;
  ServedFirmware served(std::move(projector_end), firmware::FirmwareConfig{}, o);
  std::unique_ptr<FieldLink> link = std::make_unique<ProjectorLink>(std::move(host_end));
  const SendSummary s = send_from_fixed_eye(host, scene, icao, in, eye, link, 1, 6);
  ASSERT_NE(link, nullptr);  // handed back
  EXPECT_EQ(s.loop.frames, 6);
  EXPECT_EQ(s.loop.links[1].drawn, 6u);
  EXPECT_EQ(s.loop.links[0].committed, 0u);
  const HostFrame f = host.frame(c, eye, 5, nullptr, false);
  EXPECT_EQ(s.points_per_list, f.channels[1].display_list.size());
  EXPECT_GT(s.points_per_list, 0u);
  EXPECT_GE(served.stop().status().fields_drawn, 6u);
}

}  // namespace
}  // namespace caligo::host
