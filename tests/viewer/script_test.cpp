// The viewer script's grammar (docs/viewer.md): every action with its arguments, and the
// errors a bad line gets, naming the file and line; and the line each action prints.
#include "caligo/viewer/script.hpp"

#include "caligo/viewer/results.hpp"
#include "caligo/viewer/view_settings.hpp"

#include <gtest/gtest.h>

namespace caligo::viewer {
namespace {

TEST(ViewerScript, ReadsEveryAction) {
  const Script s = parse_script(R"(# a session
0 rvr 1800ft
0s mode raster
0.5 eye 10,-300.5,5
1 heading 270    # west
1 pitch -2.5
1 forward 100m
1 forward -50ft
1 climb 3m
2 step approach=5,edge=4
2 background 0.5
2 time 2026-12-16T22:00:00Z
3 channel all
3 channel 2
3 view visibility
4 pick 960.5 540 1
4 pick 10 20
5 screenshot out/a.png
6 play
6 seek 12.5
7 pause
8 quit
)",
                                "t.script");
  ASSERT_EQ(s.actions.size(), 21u);
  EXPECT_EQ(s.actions[0].kind, ActionKind::rvr);
  EXPECT_DOUBLE_EQ(s.actions[0].value, 1800 * 0.3048);
  EXPECT_EQ(s.actions[0].line, 2);
  EXPECT_EQ(s.actions[1].mode, emulator::DrawMode::raster);
  EXPECT_DOUBLE_EQ(s.actions[2].north_m, -300.5);
  EXPECT_DOUBLE_EQ(s.actions[2].up_m, 5.0);
  EXPECT_DOUBLE_EQ(s.actions[3].value, 270.0);
  EXPECT_DOUBLE_EQ(s.actions[5].value, 100.0);
  EXPECT_DOUBLE_EQ(s.actions[6].value, -50 * 0.3048);
  EXPECT_EQ(s.actions[8].text, "approach=5,edge=4");
  EXPECT_EQ(s.actions[10].time->unix_seconds, 1797458400.0);
  EXPECT_EQ(s.actions[11].channel, -1);
  EXPECT_EQ(s.actions[12].channel, 2);
  EXPECT_TRUE(s.actions[13].visibility_view);
  EXPECT_DOUBLE_EQ(s.actions[14].x_px, 960.5);
  EXPECT_EQ(s.actions[14].channel, 1);
  EXPECT_EQ(s.actions[15].channel, 0);
  EXPECT_EQ(s.actions[16].text, "out/a.png");
  EXPECT_DOUBLE_EQ(s.actions[18].value, 12.5);
  EXPECT_EQ(s.actions[20].kind, ActionKind::quit);
}

void expect_error(const char* text, const char* message) {
  try {
    (void)parse_script(text, "bad.script");
    ADD_FAILURE() << "accepted: " << text;
  } catch (const ScriptError& e) {
    EXPECT_NE(std::string(e.what()).find(message), std::string::npos)
        << e.what() << " lacks: " << message;
  }
}

TEST(ViewerScript, RefusesBadLinesNamingTheLine) {
  expect_error("0 rvr 1800ft\nsoon rvr 700ft\n", "bad.script:2: 'soon' is not a time");
  expect_error("2 rvr 1800ft\n1 rvr 700ft\n", "bad.script:2: time 1 is before");
  expect_error("0 zoom 2\n", "bad.script:1: unknown action 'zoom'");
  expect_error("0 rvr\n", "bad.script:1: rvr takes 1 argument(s), not 0");
  expect_error("0 rvr 700 ft\n", "rvr takes 1 argument(s), not 2");
  expect_error("0 rvr 700furlongs\n", "bad.script:1: unknown unit 'furlongs'");
  expect_error("0 eye 1,2\n", "eye needs E,N,U");
  expect_error("0 eye 1,2,x\n", "'x' is not a number");
  expect_error("0 pitch 120\n", "pitch must lie in -89..89");
  expect_error("0 channel -1\n", "channel must be");
  expect_error("0 channel 1.5\n", "channel must be");
  expect_error("0 view heat\n", "view must be 'display' or 'visibility'");
  expect_error("0 pick 1\n", "pick takes 2..3 argument(s)");
  expect_error("0 mode vector\n", "bad.script:1:");
  expect_error("0 background -1\n", "background must be > 0");
  expect_error("0 time yesterday\n", "bad.script:1:");
  expect_error("0 seek -2\n", "seek must be >= 0");
  expect_error("0\n", "a time needs an action");
  expect_error("1e9 quit\n", "not a time in seconds");
}

TEST(ViewerScript, ReadsTheRefinementActions) {
  const Script s = parse_script(R"(0 threshold-point 4 0 -5.2
0 threshold-add 0.5 -5.1
0 threshold-remove 2
1 light edge candela 20000
1 light id=16 beam-h 12.5
2 undo
2 redo
3 save-threshold t.toml
3 save-lights l.toml
3 load-threshold t.toml
3 load-lights l.toml
3 dump-lights d.json
)",
                                "r.script");
  ASSERT_EQ(s.actions.size(), 12u);
  EXPECT_EQ(s.actions[0].kind, ActionKind::threshold_point);
  EXPECT_EQ(s.actions[0].point, 4);
  EXPECT_DOUBLE_EQ(s.actions[0].log10_threshold, -5.2);
  EXPECT_DOUBLE_EQ(s.actions[1].log10_background, 0.5);
  EXPECT_EQ(s.actions[2].point, 2);
  EXPECT_EQ(s.actions[3].text, "edge");
  EXPECT_EQ(s.actions[3].property, "candela");
  EXPECT_DOUBLE_EQ(s.actions[3].value, 20000.0);
  EXPECT_TRUE(s.actions[4].by_id);
  EXPECT_EQ(s.actions[4].light_id, 16u);
  EXPECT_EQ(s.actions[5].kind, ActionKind::undo);
  EXPECT_EQ(s.actions[11].text, "d.json");
  expect_error("0 light runway candela 5\n", "bad.script:1:");
  expect_error("0 light edge colour 5\n", "light property must be candela, lens, beam-h or beam-v");
  expect_error("0 light edge candela -5\n", "must be > 0");
  expect_error("0 light id=x candela 5\n", "'x' is not a number");
  expect_error("0 threshold-point 0 0 0\n", "a control point is a number 1, 2");
  expect_error("0 threshold-point 1 0\n", "threshold-point takes 3 argument(s), not 2");
}

TEST(ViewerScript, AnUnreadableFileIsNamed) {
  EXPECT_THROW((void)load_script("/nonexistent/session.script"), ScriptError);
}

// An action's JSON line: a screenshot's size, a pick's light with a calligraphic light's dwell, a
// dump's file under `lights` (not `file`), the overlay always.
TEST(EventResult, EachActionsLineHasWhatItDid) {
  ViewerEvent shot;
  shot.kind = ActionKind::screenshot;
  shot.path = "a.png";
  shot.width_px = 640;
  shot.height_px = 480;
  shot.overlay.rvr_set_m = 550.0;
  const Result r = event_result(shot);
  EXPECT_EQ(r["screenshot"], "a.png");
  EXPECT_EQ(r["width_px"], 640);
  EXPECT_FALSE(r.contains("file"));
  EXPECT_DOUBLE_EQ(r["overlay"]["rvr_set_m"].get<double>(), 550.0);

  Pick p;
  p.found = true;
  p.light.id = 42;
  p.light.path = DisplayPath::calligraphic;
  p.dwell_s = 2e-5;
  ViewerEvent pick;
  pick.kind = ActionKind::pick;
  pick.pick = p;
  const Result q = event_result(pick);
  EXPECT_EQ(q["pick"]["id"], 42);
  EXPECT_EQ(q["pick"]["path"], "calligraphic");
  EXPECT_DOUBLE_EQ(q["pick"]["dwell_s"].get<double>(), 2e-5);
  p.light.path = DisplayPath::raster;
  EXPECT_FALSE(pick_result(p).contains("dwell_s"));
  p.found = false;
  EXPECT_FALSE(pick_result(p).contains("id"));

  emulator::ModeVerification dump;
  ViewerEvent lights;
  lights.kind = ActionKind::dump_lights;
  lights.path = "l.json";
  lights.verification = &dump;
  const Result l = event_result(lights);
  EXPECT_EQ(l["lights"], "l.json");
  EXPECT_FALSE(l.contains("file"));
}

// `caligo view`'s settings: the window's size read, each bad setting named by its option.
TEST(ViewStart, TheWindowAndTheSessionFromTheirSettings) {
  setup::ConditionSettings conditions;
  ViewSettings view;
  view.window = "800x600";
  view.offscreen = true;
  view.author = "instructor";
  const ViewStart start = view_start(conditions, view);
  EXPECT_EQ(start.window.width_px, 800);
  EXPECT_EQ(start.window.height_px, 600);
  EXPECT_FALSE(start.window.visible);
  EXPECT_EQ(start.setup.author, "instructor");
  EXPECT_EQ(start.setup.threshold, start.pipeline.threshold.get());
  EXPECT_EQ(start.setup.channels, conditions.channels);
  const auto option_of = [&](const ViewSettings& v) {
    try {
      (void)view_start(conditions, v);
    } catch (const setup::SettingError& e) {
      return e.option();
    }
    return std::string("no error");
  };
  ViewSettings bad = view;
  bad.window = "8x8";
  EXPECT_EQ(option_of(bad), "--window");
  bad = view;
  bad.fields = 65;
  EXPECT_EQ(option_of(bad), "--fields");
  bad = view;
  bad.mode = "vector";
  EXPECT_EQ(option_of(bad), "--mode");
  bad = view;
  bad.display = "/nonexistent.toml";
  EXPECT_EQ(option_of(bad), "--display");
}

}  // namespace
}  // namespace caligo::viewer
