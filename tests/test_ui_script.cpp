// UI scripts (src/gui/ui_script.h): the parser reads every event kind into
// the right fields and names the file, line and expectation on errors;
// script points resolve to where they are on screen; the player runs one
// action per step through the editor's handlers, so a played script gives
// the same scene as the same gestures made directly.
#include <gtest/gtest.h>

#include <variant>
#include <vector>

#include "base/error.h"
#include "crowd/edit_ops.h"
#include "crowd/polygon.h"
#include "crowd/scene_json.h"
#include "gui/crowd_editor.h"
#include "gui/ui_script.h"
#include "test_support.h"
#include "test_support_crowd.h"

using namespace troupe;
using crowd::Vec2;
using gui::CrowdEditor;
using gui::ScriptPoint;
using gui::UiEvent;

namespace {

void expect_near(Vec2 a, Vec2 b, double tol) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
}

// Two characters (ids 7 and 8) walking along +x, 0.6 m apart.
crowd::Scene walkers() {
  crowd::Scene s;
  s.characters.push_back(test::walker(7, {0, 0}, {0.05, 0}, 60));
  s.characters.push_back(test::walker(8, {0, 0.6}, {0.05, 0}, 60));
  crowd::validate(s);
  return s;
}

// The editor laid out as the window lays it out (crowd_editor_app.cpp):
// the top view above, the time-track panel below, both fitted; then
// zoomed out so that cages and lassos stay inside the top view.
CrowdEditor laid_out(crowd::Scene s) {
  CrowdEditor ed(std::move(s), "");
  ed.view().origin = {0, 0}, ed.view().size = {800, 420};
  ed.time_view().origin = {0, 420}, ed.time_view().size = {800, 180};
  ed.fit_view();
  ed.view().zoom_at({400, 210}, 0.5);  // room around the paths for the cages' margins and the lassos
  return ed;
}

// The editor with a cage (index 0) around both characters.
CrowdEditor caged_editor() {
  CrowdEditor ed = laid_out(walkers());
  crowd::MakeCageOp op;
  op.characters = {7, 8};
  op.margin = 0.5;
  EXPECT_TRUE(ed.apply(op)) << ed.message();
  return ed;
}

// A script whose event 1 (line 3) is `bad`; returns the parse error.
std::string error_for(const std::string& bad) {
  const std::string text =
      "{\"format\": \"troupe-ui-script\", \"version\": 1, \"events\": [\n"
      "  {\"key\": \"l\"},\n  " +
      bad + "\n]}\n";
  return test::error_of([&] { gui::parse_ui_script(text, "ui.json"); });
}

// Steps the player to the end; returns the number of steps.
int play_all(gui::UiScriptPlayer& player, CrowdEditor& ed) {
  std::string shot;
  int n = 0;
  while (player.step(ed, shot)) ++n;
  return n;
}

}  // namespace

// ---- parsing ----

// Every event kind and every point kind, with their fields and lines.
TEST(UiScriptParse, ReadsEveryEventKindWithItsFields) {
  const char* text = R"({"format": "troupe-ui-script", "version": 1, "events": [
  {"down": [10, 20], "button": "right", "mods": ["shift", "ctrl"]},
  {"move": {"world": [1.5, -2]}},
  {"up": {"pixels": [30, 40], "by": [1, 2]}, "button": "middle"},
  {"drag": [{"vertex": [1, 3]}, {"point": [7, 12], "by": [-5, 6]}, [100, 200]], "steps": 4, "mods": ["alt"]},
  {"drag": [[0, 0], {"track": [0.5, 1]}]},
  {"scroll": [400, 300], "clicks": -2.5},
  {"key": "ctrl+shift+z"},
  {"tool": "pin"},
  {"command": "resolve_collisions"},
  {"time": 1.25},
  {"frames": 3},
  {"screenshot": "after.png"},
  {"save_edit_script": "ops.json"}
]})";
  const auto ev = gui::parse_ui_script(text, "ui.json");
  ASSERT_EQ(ev.size(), 13u);
  using K = UiEvent::Kind;
  using P = ScriptPoint::Kind;
  for (std::size_t k = 0; k < ev.size(); ++k) EXPECT_EQ(ev[k].line, static_cast<long>(k) + 2) << k;

  EXPECT_EQ(ev[0].kind, K::down);
  ASSERT_EQ(ev[0].points.size(), 1u);
  EXPECT_EQ(ev[0].points[0].kind, P::pixels);
  EXPECT_EQ(ev[0].points[0].xy, (Vec2{10, 20}));
  EXPECT_EQ(ev[0].button, gui::kRight);
  EXPECT_EQ(ev[0].mods, gui::kShift | gui::kCtrl);

  EXPECT_EQ(ev[1].kind, K::move);
  EXPECT_EQ(ev[1].points[0].kind, P::world);
  EXPECT_EQ(ev[1].points[0].xy, (Vec2{1.5, -2}));
  EXPECT_EQ(ev[1].button, gui::kLeft);
  EXPECT_EQ(ev[1].mods, 0);

  EXPECT_EQ(ev[2].kind, K::up);
  EXPECT_EQ(ev[2].points[0].kind, P::pixels);
  EXPECT_EQ(ev[2].points[0].xy, (Vec2{30, 40}));
  EXPECT_EQ(ev[2].points[0].by, (Vec2{1, 2}));
  EXPECT_EQ(ev[2].button, gui::kMiddle);

  EXPECT_EQ(ev[3].kind, K::drag);
  ASSERT_EQ(ev[3].points.size(), 3u);
  EXPECT_EQ(ev[3].points[0].kind, P::vertex);
  EXPECT_EQ(ev[3].points[0].cage, 1);
  EXPECT_EQ(ev[3].points[0].vertex, 3);
  EXPECT_EQ(ev[3].points[1].kind, P::path_point);
  EXPECT_EQ(ev[3].points[1].character, 7);
  EXPECT_EQ(ev[3].points[1].index, 12);
  EXPECT_EQ(ev[3].points[1].by, (Vec2{-5, 6}));
  EXPECT_EQ(ev[3].points[2].kind, P::pixels);
  EXPECT_EQ(ev[3].points[2].xy, (Vec2{100, 200}));
  EXPECT_EQ(ev[3].steps, 4);
  EXPECT_EQ(ev[3].mods, gui::kAlt);
  EXPECT_EQ(ev[3].button, gui::kLeft);

  EXPECT_EQ(ev[4].kind, K::drag);  // defaults
  EXPECT_EQ(ev[4].points[1].kind, P::track);
  EXPECT_EQ(ev[4].points[1].xy, (Vec2{0.5, 1}));
  EXPECT_EQ(ev[4].steps, 10);
  EXPECT_EQ(ev[4].mods, 0);

  EXPECT_EQ(ev[5].kind, K::scroll);
  EXPECT_EQ(ev[5].points[0].xy, (Vec2{400, 300}));
  EXPECT_EQ(ev[5].number, -2.5);
  EXPECT_EQ(ev[6].kind, K::key);
  EXPECT_EQ(ev[6].text, "ctrl+shift+z");
  EXPECT_EQ(ev[7].kind, K::tool);
  EXPECT_EQ(ev[7].text, "pin");
  EXPECT_EQ(ev[8].kind, K::command);
  EXPECT_EQ(ev[8].text, "resolve_collisions");
  EXPECT_EQ(ev[9].kind, K::time);
  EXPECT_EQ(ev[9].number, 1.25);
  EXPECT_EQ(ev[10].kind, K::frames);
  EXPECT_EQ(ev[10].number, 3);
  EXPECT_EQ(ev[11].kind, K::screenshot);
  EXPECT_EQ(ev[11].text, "after.png");
  EXPECT_EQ(ev[12].kind, K::save_edit_script);
  EXPECT_EQ(ev[12].text, "ops.json");

  // A scroll without "clicks" is one click in.
  const auto one =
      gui::parse_ui_script(R"({"format": "troupe-ui-script", "version": 1, "events": [{"scroll": [1, 2]}]})", "s.json");
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0].number, 1);
}

// Errors name the file, the event's line and location, and what was expected.
TEST(UiScriptParse, ErrorsNameFileLineAndWhatWasExpected) {
  const auto has = [](const std::string& e, const std::string& needle) {
    EXPECT_NE(e.find(needle), std::string::npos) << "\"" << needle << "\" not in: " << e;
  };
  has(error_for(R"({"jump": [1, 2]})"), "ui.json:3: events[1]: unknown event (expected down, move");
  has(error_for(R"({"move": [1]})"), "ui.json:3: events[1].move: expected [x, y]");
  has(error_for(R"({"move": "here"})"), "ui.json:3: events[1].move: expected a point");
  has(error_for(R"({"move": [1, "a"]})"), "ui.json:3: events[1].move[1]: expected a number");
  has(error_for(R"({"move": {"vertex": [0, 1.5]}})"), "ui.json:3: events[1].move.vertex[1]: expected a whole number");
  has(error_for(R"({"move": {"world": [0, 1], "vertex": [0, 1]}})"), "events[1].move: expected exactly one of");
  has(error_for(R"({"move": {"vertx": [0, 1]}})"), "ui.json:3: events[1].move.vertx: unknown key \"vertx\"");
  has(error_for(R"({"drag": [[0, 0]], "steps": 3})"), "ui.json:3: events[1].drag: expected at least 2 points");
  has(error_for(R"({"drag": [[0, 0], [1, 1]], "steps": 0})"), "ui.json:3: events[1].steps: expected 1");
  has(error_for(R"({"tool": "hammer"})"),
      "ui.json:3: events[1].tool: expected \"select\", \"lasso\", \"cut\" or \"pin\"");
  has(error_for(R"({"command": "explode"})"), "ui.json:3: events[1].command: unknown command \"explode\"");
  has(error_for(R"({"key": "l", "colour": 2})"), "ui.json:3: events[1].colour: unknown key \"colour\" for this event");
  has(error_for(R"({"down": [1, 2], "steps": 2})"), "ui.json:3: events[1].steps: unknown key \"steps\"");
  has(error_for(R"({"down": [1, 2], "button": "thumb"})"), "ui.json:3: events[1].button: expected \"left\"");
  has(error_for(R"({"down": [1, 2], "mods": ["super"]})"), "ui.json:3: events[1].mods: expected \"shift\"");
  has(error_for(R"({"key": ""})"), "ui.json:3: events[1].key: expected a non-empty string");
  has(error_for(R"({"frames": 0})"), "ui.json:3: events[1].frames: expected 1 … 10000000 frames");
  has(error_for("{}"), "ui.json:3: events[1]: expected an event object");
  has(error_for(R"({"key": "l",})"), "ui.json:3:");  // invalid JSON: still the line
  has(test::error_of([] { gui::parse_ui_script(R"({"format": "troupe-ops", "events": []})", "f.json"); }),
      "f.json:1: expected a list of events or {\"format\": \"troupe-ui-script\"");
  has(test::error_of([] {
        gui::parse_ui_script("{\"format\": \"troupe-ui-script\",\n\"version\": 2, \"events\": []}", "v.json");
      }),
      "v.json:2: version: expected version 1");
  EXPECT_THROW(gui::parse_ui_script(
                   R"({"format": "troupe-ui-script", "version": 1, "events": [{"key": "l"}, {"tilt": 1}]})", "t.json"),
               troupe::base::ParseError);
}

// A bare array of events is accepted too.
TEST(UiScriptParse, BareArrayOfEventsIsAccepted) {
  const auto ev = gui::parse_ui_script("[\n{\"key\": \"l\"},\n{\"frames\": 2}\n]", "bare.json");
  ASSERT_EQ(ev.size(), 2u);
  EXPECT_EQ(ev[1].kind, UiEvent::Kind::frames);
  const std::string e =
      test::error_of([] { gui::parse_ui_script("[\n{\"key\": \"l\"},\n{\"tool\": \"hammer\"}\n]", "bare.json"); });
  EXPECT_NE(e.find("bare.json:"), std::string::npos) << e;
  EXPECT_NE(e.find("tool"), std::string::npos) << e;
  // Lines are found in the bare form too.
  EXPECT_NE(e.find("bare.json:3:"), std::string::npos) << e;
  EXPECT_EQ(ev[1].line, 3);
}

// ---- points ----

// Each point kind resolves to where it is on screen now, plus "by" pixels;
// a missing vertex or path point is an error naming it.
TEST(UiScriptPoints, ResolvePixelsWorldVertexAndPathPoint) {
  CrowdEditor ed = caged_editor();
  const gui::View2D& v = ed.view();
  ScriptPoint p;
  p.kind = ScriptPoint::Kind::pixels, p.xy = {12, 34}, p.by = {1, -1};
  EXPECT_EQ(gui::resolve_point(ed, p), (Vec2{13, 33}));
  p.kind = ScriptPoint::Kind::world, p.xy = {1.5, 0.3}, p.by = {};
  expect_near(gui::resolve_point(ed, p), v.to_screen({1.5, 0.3}), 1e-12);
  p.by = {5, 7};
  expect_near(gui::resolve_point(ed, p), v.to_screen({1.5, 0.3}) + Vec2{5, 7}, 1e-12);
  p.kind = ScriptPoint::Kind::vertex, p.cage = 0, p.vertex = 2, p.by = {-3, 4};
  expect_near(gui::resolve_point(ed, p), v.to_screen(ed.scene().cages[0].boundary[2]) + Vec2{-3, 4}, 1e-12);
  p.kind = ScriptPoint::Kind::path_point, p.character = 8, p.index = 20, p.by = {};
  expect_near(gui::resolve_point(ed, p), v.to_screen({1.0, 0.6}), 1e-9);
  // The screen position follows the view.
  ed.view().pan_pixels({40, 0});
  expect_near(gui::resolve_point(ed, p), v.to_screen({1.0, 0.6}), 1e-9);
  // Track points, and the vertices of a time cage, are in the time panel.
  p.kind = ScriptPoint::Kind::track, p.xy = {0.5, 1}, p.by = {2, 0};
  expect_near(gui::resolve_point(ed, p), ed.time_view().to_screen({0.5, 1}) + Vec2{2, 0}, 1e-12);
  crowd::ConvertOp to_time;
  ASSERT_TRUE(ed.apply(to_time)) << ed.message();
  p.kind = ScriptPoint::Kind::vertex, p.cage = 0, p.vertex = 1, p.by = {};
  expect_near(gui::resolve_point(ed, p), ed.time_view().to_screen(ed.scene().cages[0].boundary[1]), 1e-12);

  p.kind = ScriptPoint::Kind::vertex, p.cage = 0, p.vertex = 99;
  EXPECT_NE(test::error_of([&] { gui::resolve_point(ed, p); }).find("no vertex 99 of cage 0"), std::string::npos);
  p.cage = 3, p.vertex = 0;
  EXPECT_NE(test::error_of([&] { gui::resolve_point(ed, p); }).find("of cage 3"), std::string::npos);
  p.kind = ScriptPoint::Kind::path_point, p.character = 9, p.index = 0;
  EXPECT_NE(test::error_of([&] { gui::resolve_point(ed, p); }).find("of character 9"), std::string::npos);
  p.character = 7, p.index = 60;  // one past the end
  EXPECT_NE(test::error_of([&] { gui::resolve_point(ed, p); }).find("no path point 60"), std::string::npos);
}

// ---- the player ----

// A lasso drag plays as a press, `steps` moves per segment and a release,
// one action per step(): the stroke grows by one point per move step, and
// the cage appears at the last step.
TEST(UiScriptPlayer, DragIsPressThenStepsMovesPerSegmentThenRelease) {
  CrowdEditor ed = laid_out(walkers());
  ed.set_tool(gui::Tool::lasso);
  const int steps = 3;
  gui::UiScriptPlayer player(gui::parse_ui_script(
      R"({"format": "troupe-ui-script", "version": 1, "events": [
      {"drag": [{"world": [-0.4, -0.4]}, {"world": [3.4, -0.4]}, {"world": [3.4, 1.0]}, {"world": [-0.4, 1.0]}], "steps": 3}]})",
      "lasso.json"));
  std::string shot;
  ASSERT_TRUE(player.step(ed, shot));  // the press
  EXPECT_EQ(ed.stroke().size(), 1u);
  expect_near(ed.stroke()[0], {-0.4, -0.4}, 1e-9);
  for (int k = 1; k <= 3 * steps; ++k) {
    EXPECT_FALSE(player.done());
    ASSERT_TRUE(player.step(ed, shot));
    EXPECT_EQ(ed.stroke().size(), static_cast<std::size_t>(1 + k)) << k;
    EXPECT_TRUE(ed.scene().cages.empty());
  }
  expect_near(ed.stroke().back(), {-0.4, 1.0}, 1e-9);
  expect_near(ed.stroke()[static_cast<std::size_t>(steps)], {3.4, -0.4}, 1e-9);  // the first segment's end
  EXPECT_FALSE(player.done());
  ASSERT_TRUE(player.step(ed, shot));  // the release
  EXPECT_TRUE(player.done());
  EXPECT_EQ(ed.scene().cages.size(), 1u) << ed.message();
  EXPECT_TRUE(ed.stroke().empty());
  EXPECT_FALSE(player.step(ed, shot));
}

// A select-tool drag on a vertex: nothing at the press, the opening drag
// at the first move, one move op per further move step, the release last.
TEST(UiScriptPlayer, VertexDragRecordsOneOpPerMoveStep) {
  CrowdEditor ed = caged_editor();
  const std::size_t h0 = ed.session().history().size();
  const int steps = 5;
  gui::UiScriptPlayer player(gui::parse_ui_script(
      R"([{"drag": [{"vertex": [0, 1]}, {"vertex": [0, 1], "by": [30, -20]}], "steps": 5}])", "drag.json"));
  std::string shot;
  ASSERT_TRUE(player.step(ed, shot));
  EXPECT_EQ(ed.session().history().size(), h0);
  for (int k = 1; k <= steps; ++k) {
    ASSERT_TRUE(player.step(ed, shot));
    ASSERT_EQ(ed.session().history().size(), h0 + static_cast<std::size_t>(k)) << ed.message();
    const auto& last = ed.session().history().back();
    if (k == 1)
      EXPECT_TRUE(std::holds_alternative<crowd::DragOp>(last));
    else
      EXPECT_TRUE(std::holds_alternative<crowd::MoveOp>(last));
    EXPECT_TRUE(ed.dragging());
  }
  ASSERT_TRUE(player.step(ed, shot));
  EXPECT_TRUE(std::holds_alternative<crowd::ReleaseOp>(ed.session().history().back()));
  EXPECT_FALSE(ed.dragging());
  EXPECT_TRUE(player.done());
}

// A frames event takes N steps doing nothing; the next event runs after it.
TEST(UiScriptPlayer, FramesEventTakesNSteps) {
  CrowdEditor ed = laid_out(walkers());
  gui::UiScriptPlayer player(gui::parse_ui_script(R"([{"frames": 4}, {"key": "l"}])", "frames.json"));
  std::string shot;
  for (int k = 0; k < 4; ++k) {
    ASSERT_TRUE(player.step(ed, shot)) << k;
    EXPECT_EQ(ed.tool(), gui::Tool::select) << k;
    EXPECT_TRUE(shot.empty());
  }
  ASSERT_TRUE(player.step(ed, shot));
  EXPECT_EQ(ed.tool(), gui::Tool::lasso);
  EXPECT_TRUE(player.done());
  EXPECT_FALSE(player.step(ed, shot));
}

// A screenshot event hands the file name out for the window, for that step only.
TEST(UiScriptPlayer, ScreenshotReturnsTheFileNameThroughStep) {
  CrowdEditor ed = laid_out(walkers());
  gui::UiScriptPlayer player(gui::parse_ui_script(R"([{"screenshot": "after.png"}, {"frames": 1}])", "shot.json"));
  std::string shot = "stale";
  ASSERT_TRUE(player.step(ed, shot));
  EXPECT_EQ(shot, "after.png");
  ASSERT_TRUE(player.step(ed, shot));
  EXPECT_EQ(shot, "");
  EXPECT_EQ(play_all(player, ed), 0);
}

// Tool, key, command, time and scroll events each act in one step.
TEST(UiScriptPlayer, ToolKeyCommandTimeAndScrollEvents) {
  CrowdEditor ed = laid_out(walkers());
  const double ppm = ed.view().pixels_per_metre;
  gui::UiScriptPlayer player(gui::parse_ui_script(
      R"([{"tool": "cut"}, {"key": "p"}, {"command": "play"}, {"time": 0.5}, {"scroll": [400, 300], "clicks": 1},
          {"command": "pause"}])",
      "misc.json"));
  std::string shot;
  ASSERT_TRUE(player.step(ed, shot));
  EXPECT_EQ(ed.tool(), gui::Tool::cut);
  ASSERT_TRUE(player.step(ed, shot));
  EXPECT_EQ(ed.tool(), gui::Tool::pin);
  ASSERT_TRUE(player.step(ed, shot));
  EXPECT_TRUE(ed.playing);
  ASSERT_TRUE(player.step(ed, shot));
  EXPECT_DOUBLE_EQ(ed.time(), 0.5);
  ASSERT_TRUE(player.step(ed, shot));
  EXPECT_NEAR(ed.view().pixels_per_metre, ppm * 1.15, 1e-9);
  ASSERT_TRUE(player.step(ed, shot));
  EXPECT_FALSE(ed.playing);
  EXPECT_TRUE(player.done());
}

// A save_edit_script event writes the session's history, which reads back as the same ops.
TEST(UiScriptPlayer, SaveEditScriptWritesTheHistory) {
  test::ScratchDir dir("gui-ui-script");
  const std::string path = dir.file("ops.json");
  CrowdEditor ed = caged_editor();
  nlohmann::json event = nlohmann::json::object();
  event["save_edit_script"] = path;
  gui::UiScriptPlayer player(gui::parse_ui_script(nlohmann::json::array({event}).dump(), "save.json"));
  EXPECT_EQ(play_all(player, ed), 1);
  const auto ops = crowd::load_ops(path);
  ASSERT_EQ(ops.size(), ed.session().history().size());
  for (std::size_t k = 0; k < ops.size(); ++k) EXPECT_TRUE(ops[k].op == ed.session().history()[k]) << k;
}

// A point that does not resolve stops the script with an error naming the script line.
TEST(UiScriptPlayer, UnresolvablePointThrowsNamingTheScriptLine) {
  CrowdEditor ed = caged_editor();
  gui::UiScriptPlayer player(
      gui::parse_ui_script("[\n{\"frames\": 1},\n{\"down\": {\"vertex\": [4, 0]}}\n]", "bad.json"));
  std::string shot;
  ASSERT_TRUE(player.step(ed, shot));
  const std::string e = test::error_of([&] { player.step(ed, shot); });
  EXPECT_NE(e.find("script line"), std::string::npos) << e;
  EXPECT_NE(e.find("no vertex 0 of cage 4"), std::string::npos) << e;
}

// A script that lassos and drags gives, step by step, the same scene and
// history as the same gestures made by calling the handlers directly.
TEST(UiScriptPlayer, PlayedScriptEqualsCallingTheHandlersDirectly) {
  const std::vector<Vec2> lasso = {{-0.4, -0.4}, {3.4, -0.4}, {3.4, 1.0}, {-0.4, 1.0}};
  const int lasso_steps = 3, drag_steps = 6;
  const Vec2 by{45, -25};

  CrowdEditor played = laid_out(walkers());
  // The same lasso, steps and offset as above, as a script.
  const char* script = R"([
    {"tool": "lasso"},
    {"drag": [{"world": [-0.4, -0.4]}, {"world": [3.4, -0.4]}, {"world": [3.4, 1.0]}, {"world": [-0.4, 1.0]}], "steps": 3},
    {"tool": "select"},
    {"drag": [{"vertex": [0, 2]}, {"vertex": [0, 2], "by": [45, -25]}], "steps": 6}])";
  gui::UiScriptPlayer player(gui::parse_ui_script(script, "both.json"));
  EXPECT_EQ(play_all(player, played), 1 + (2 + 3 * lasso_steps) + 1 + (2 + drag_steps));

  CrowdEditor direct = laid_out(walkers());
  // The player's moves: a + (s / steps)·(b − a) along each segment, in pixels.
  const auto gesture = [&](const std::vector<Vec2>& px, int steps) {
    direct.mouse_down(px.front(), gui::kLeft, 0);
    for (std::size_t seg = 0; seg + 1 < px.size(); ++seg)
      for (int s = 1; s <= steps; ++s)
        direct.mouse_move(px[seg] + (static_cast<double>(s) / steps) * (px[seg + 1] - px[seg]));
    direct.mouse_up(px.back(), gui::kLeft);
  };
  direct.set_tool(gui::Tool::lasso);
  std::vector<Vec2> px;
  for (Vec2 w : lasso) px.push_back(direct.view().to_screen(w));
  gesture(px, lasso_steps);
  ASSERT_EQ(direct.scene().cages.size(), 1u) << direct.message();
  direct.set_tool(gui::Tool::select);
  const Vec2 v = direct.view().to_screen(direct.scene().cages[0].boundary[2]);
  gesture({v, v + by}, drag_steps);

  ASSERT_EQ(played.scene().cages.size(), 1u) << played.message();
  EXPECT_FALSE(played.message_is_error()) << played.message();
  EXPECT_TRUE(std::holds_alternative<crowd::ReleaseOp>(played.session().history().back()));
  EXPECT_EQ(played.session().history().size(),
            static_cast<std::size_t>(drag_steps) + 2u);  // make_cage, drag, moves, release
  EXPECT_TRUE(played.session().history() == direct.session().history());
  EXPECT_EQ(crowd::scene_to_json(played.scene()), crowd::scene_to_json(direct.scene()));
}

TEST(UiScriptParse, DeepNestingIsRefusedWithTheFileName) {
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  try {
    gui::parse_ui_script(deep, "deep.json");
    FAIL() << "accepted JSON nested 100000 deep";
  } catch (const base::ParseError& e) {
    EXPECT_EQ(e.file(), "deep.json");
    EXPECT_NE(std::string(e.what()).find("deep"), std::string::npos) << e.what();
  }
}

TEST(UiScriptParse, FormatOrVersionOfAnotherTypeIsAParseError) {
  // Found by fuzzing: json::value() threw json's own type_error out of the reader.
  for (const char* text : {R"({"format": "troupe-ui-script", "version": [1], "events": []})",
                           R"({"format": 7, "version": 1, "events": []})",
                           R"({"format": "troupe-ui-script", "version": "1", "events": []})"}) {
    try {
      gui::parse_ui_script(text, "typed.json");
      FAIL() << "accepted " << text;
    } catch (const base::ParseError& e) {
      EXPECT_EQ(e.file(), "typed.json");
      EXPECT_EQ(std::string(e.what()).find("json.exception"), std::string::npos) << e.what();
    }
  }
}
