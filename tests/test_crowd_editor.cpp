// The crowd editor's window-less logic (src/gui/crowd_editor.h, view2d.h):
// the top view's camera, the lasso and select tools as mouse gestures, the
// ops they record in the session's history (which must replay to the same
// scene), pins, shortcuts, saving and autosave, selection commands and
// playback. Scenes are a few characters walking in straight lines.
#include <gtest/gtest.h>

#include <filesystem>
#include <variant>
#include <vector>

#include "crowd/edit_ops.h"
#include "crowd/edit_session.h"
#include "crowd/polygon.h"
#include "crowd/scene_json.h"
#include "gui/crowd_editor.h"
#include "gui/view2d.h"
#include "test_support.h"
#include "test_support_crowd.h"

using namespace troupe;
using crowd::Vec2;
using gui::CrowdEditor;
using gui::Tool;
using gui::View2D;

namespace {

void expect_near(Vec2 a, Vec2 b, double tol, const char* what = "") {
  EXPECT_NEAR(a.x, b.x, tol) << what;
  EXPECT_NEAR(a.y, b.y, tol) << what;
}

// Two characters walking along +x side by side (y = 0 and y = 0.6) from
// frame 0, and a third far north (y = 4) that starts at frame 30.
crowd::Scene walkers() {
  crowd::Scene s;
  s.characters.push_back(test::walker(1, {0, 0}, {0.05, 0}, 60));
  s.characters.push_back(test::walker(2, {0, 0.6}, {0.05, 0}, 60));
  s.characters.push_back(test::walker(3, {0, 4}, {0.05, 0}, 60, 30));  // from frame 30
  crowd::validate(s);
  return s;
}

// The editor laid out as the window lays it out (crowd_editor_app.cpp):
// the top view above, the time-track panel below, both fitted; then
// zoomed out so that cages and lassos stay inside the top view.
CrowdEditor laid_out(crowd::Scene s, std::string path = "", gui::EditorOptions opt = {}) {
  CrowdEditor ed(std::move(s), std::move(path), std::move(opt));
  ed.view().origin = {0, 0}, ed.view().size = {800, 420};
  ed.time_view().origin = {0, 420}, ed.time_view().size = {800, 180};
  ed.fit_view();
  ed.view().zoom_at({400, 210}, 0.6);  // room around the paths for the cages' margins and the lassos
  return ed;
}

// Lassos around the two southern walkers, and around the northern one.
const std::vector<Vec2> kSouth = {{-0.4, -0.4}, {1.5, -0.4}, {3.4, -0.4}, {3.4, 1.0}, {1.5, 1.0}, {-0.4, 1.0}};
const std::vector<Vec2> kNorth = {{-0.4, 3.6}, {1.5, 3.6}, {3.4, 3.6}, {3.4, 4.4}, {1.5, 4.4}, {-0.4, 4.4}};

// A lasso gesture through the points (of the top view, or of the time
// panel): press at the first, a move to each further one, release where
// the last move was (a repeat, dropped).
void lasso(CrowdEditor& ed, const std::vector<Vec2>& pts, int mods = 0,
           crowd::CageDomain panel = crowd::CageDomain::space) {
  ed.set_tool(Tool::lasso);
  const View2D& v = ed.view_of(panel);
  ed.mouse_down(v.to_screen(pts.front()), gui::kLeft, mods);
  for (std::size_t k = 1; k < pts.size(); ++k) ed.mouse_move(v.to_screen(pts[k]));
  ed.mouse_up(v.to_screen(pts.back()), gui::kLeft);
}

// A select-tool drag of a cage vertex: press on it, `n` moves of `step`
// metres each, release. Returns the last mouse position in world metres.
Vec2 drag_vertex(CrowdEditor& ed, int cage, int vertex, Vec2 step, int n) {
  ed.set_tool(Tool::select);
  const Vec2 v = ed.scene().cages[static_cast<std::size_t>(cage)].boundary[static_cast<std::size_t>(vertex)];
  ed.mouse_down(ed.view().to_screen(v), gui::kLeft);
  Vec2 at = v;
  for (int k = 1; k <= n; ++k) {
    at = v + static_cast<double>(k) * step;
    ed.mouse_move(ed.view().to_screen(at));
  }
  ed.mouse_up(ed.view().to_screen(at), gui::kLeft);
  return at;
}

// The editor with one cage around the two southern walkers (cage 0, selected).
CrowdEditor south_cage_editor(gui::EditorOptions opt = {}, std::string path = "") {
  CrowdEditor ed = laid_out(walkers(), std::move(path), std::move(opt));
  lasso(ed, kSouth);
  EXPECT_EQ(ed.scene().cages.size(), 1u) << ed.message();
  return ed;
}

// A left click (press and release, no motion) at a world point of the top view.
void click(CrowdEditor& ed, Vec2 world, int mods = 0) {
  ed.mouse_down(ed.view().to_screen(world), gui::kLeft, mods);
  ed.mouse_up(ed.view().to_screen(world), gui::kLeft);
}

}  // namespace

// ---- View2D ----

// Screen and world conversions are inverse, also off-centre and zoomed.
TEST(View2D, ToWorldUndoesToScreen) {
  View2D v;
  v.centre = {3.5, -2}, v.pixels_per_metre = 37.5, v.origin = {120, 40}, v.size = {640, 480};
  for (double aspect : {0.25, 1.0}) {  // 0.25: a time panel's stretched rows
    v.aspect = aspect;
    for (Vec2 p : {Vec2{0, 0}, Vec2{-17.25, 9.5}, Vec2{1e3, -1e3}}) expect_near(v.to_world(v.to_screen(p)), p, 1e-9);
  }
  // The centre is drawn at the canvas's middle; north is up (smaller y).
  expect_near(v.to_screen({3.5, -2}), {120 + 320, 40 + 240}, 1e-12);
  EXPECT_LT(v.to_screen({3.5, -1}).y, v.to_screen({3.5, -2}).y);
}

// Zooming about the mouse keeps the world point under it where it was, and scales.
TEST(View2D, ZoomAtKeepsTheWorldPointUnderTheMouse) {
  View2D v;
  v.centre = {1, 2}, v.pixels_per_metre = 40, v.origin = {10, 20};
  const Vec2 mouse{150, 470};
  const Vec2 under = v.to_world(mouse);
  v.zoom_at(mouse, 2.5);
  EXPECT_DOUBLE_EQ(v.pixels_per_metre, 100);
  expect_near(v.to_world(mouse), under, 1e-9);
  v.zoom_at(mouse, 0.3);
  expect_near(v.to_world(mouse), under, 1e-9);
  expect_near(v.to_screen(under), mouse, 1e-7);
}

// Panning by a mouse motion moves the world with the mouse.
TEST(View2D, PanPixelsMovesTheWorldWithTheMouse) {
  View2D v;
  v.centre = {-4, 7}, v.pixels_per_metre = 25;
  const Vec2 grab{300, 200}, motion{37, -12};
  const Vec2 w = v.to_world(grab);
  v.pan_pixels(motion);
  expect_near(v.to_screen(w), grab + motion, 1e-9);
}

// fit frames the box: centred, inside the canvas with the margin on every
// side, and tight (the margin exactly) along the limiting axis.
TEST(View2D, FitFramesTheBoxInsideTheCanvasWithTheMargin) {
  View2D v;
  v.origin = {50, 30}, v.size = {800, 600};
  const Vec2 lo{-3, 1}, hi{9, 5};  // 12 × 4 m: width limits
  v.fit(lo, hi, 20);
  expect_near(v.centre, {3, 3}, 1e-12);
  EXPECT_NEAR(v.pixels_per_metre, 760.0 / 12, 1e-12);
  const Vec2 a = v.to_screen(lo), b = v.to_screen(hi);  // hi is north: the top
  expect_near({a.x, b.x}, {50 + 20, 50 + 800 - 20}, 1e-9);
  EXPECT_TRUE(b.y >= 30 + 20 - 1e-9 && a.y <= 30 + 600 - 20 + 1e-9) << a.y << " " << b.y;
  // Stretched (the time panel): tight along both axes.
  v.fit(lo, hi, 20, true);
  expect_near(v.to_screen(lo), {70, 30 + 600 - 20}, 1e-9);
  expect_near(v.to_screen(hi), {50 + 800 - 20, 50}, 1e-9);
}

// ---- lasso ----

// A lasso gesture makes exactly one cage, records make_cage with the
// stroke's world points, and the cage is what the session makes of that op.
TEST(CrowdEditorLasso, MakesOneCageFromTheStrokesWorldPoints) {
  CrowdEditor ed = laid_out(walkers());
  const std::size_t ops_before = ed.session().history().size();
  lasso(ed, kSouth);
  ASSERT_EQ(ed.scene().cages.size(), 1u) << ed.message();
  EXPECT_FALSE(ed.message_is_error()) << ed.message();
  EXPECT_EQ(ed.selected_cage(), 0);
  EXPECT_TRUE(ed.stroke().empty());
  ASSERT_EQ(ed.session().history().size(), ops_before + 1);
  const auto* op = std::get_if<crowd::MakeCageOp>(&ed.session().history().back());
  ASSERT_NE(op, nullptr);
  ASSERT_EQ(op->lasso.size(), kSouth.size());
  for (std::size_t k = 0; k < kSouth.size(); ++k) expect_near(op->lasso[k], kSouth[k], 1e-9, "lasso point");
  EXPECT_EQ(op->margin, gui::EditorOptions{}.margin);
  EXPECT_EQ(op->max_vertices, gui::EditorOptions{}.max_vertices);
  crowd::EditSession reference(walkers());
  reference.apply(*op);
  EXPECT_TRUE(ed.scene().cages[0] == reference.scene().cages[0]);
  EXPECT_TRUE(ed.scene() == reference.scene());
}

// A click without motion is no lasso: no cage, no op, an error message.
TEST(CrowdEditorLasso, ClickWithoutMotionMakesNoCageAndSaysWhy) {
  CrowdEditor ed = laid_out(walkers());
  ed.set_tool(Tool::lasso);
  click(ed, {1, 0.3});
  EXPECT_TRUE(ed.scene().cages.empty());
  EXPECT_TRUE(ed.session().history().empty());
  EXPECT_TRUE(ed.message_is_error());
  EXPECT_NE(ed.message().find("lasso"), std::string::npos) << ed.message();
}

// Shift-lasso appends the lassoed points to the selected cage; Alt-lasso
// crops them out of it. Each is the op "append" / "crop" on the selected
// cage, and gives what the session gives for the same op.
TEST(CrowdEditorLasso, ShiftAppendsAndAltCropsTheSelectedCage) {
  CrowdEditor ed = south_cage_editor();
  crowd::EditSession reference(walkers());
  reference.apply(ed.session().history().back());

  lasso(ed, kNorth, gui::kShift);
  ASSERT_EQ(ed.scene().cages.size(), 1u) << ed.message();
  ASSERT_FALSE(ed.message_is_error()) << ed.message();
  const crowd::EditOp& append = ed.session().history().back();
  EXPECT_EQ(crowd::op_name(append), "append");
  ASSERT_TRUE(std::holds_alternative<crowd::AppendOp>(append));
  EXPECT_EQ(std::get<crowd::AppendOp>(append).cage, 0);
  EXPECT_TRUE(crowd::point_in_polygon(ed.scene().cages[0].boundary, {1.5, 4}));  // the northern walker is in now
  reference.apply(append);
  EXPECT_TRUE(ed.scene() == reference.scene());

  const std::vector<Vec2> west = {{-0.4, -0.4}, {0.7, -0.4}, {1.4, -0.4}, {1.4, 4.4}, {0.7, 4.4}, {-0.4, 4.4}};
  lasso(ed, west, gui::kAlt);
  ASSERT_EQ(ed.scene().cages.size(), 1u) << ed.message();
  ASSERT_FALSE(ed.message_is_error()) << ed.message();
  const crowd::EditOp& crop = ed.session().history().back();
  EXPECT_EQ(crowd::op_name(crop), "crop");
  ASSERT_TRUE(std::holds_alternative<crowd::CropOp>(crop));
  EXPECT_FALSE(crowd::point_in_polygon(ed.scene().cages[0].boundary, {0.2, 0}));  // the western points are out
  EXPECT_TRUE(crowd::point_in_polygon(ed.scene().cages[0].boundary, {2.5, 0}));
  reference.apply(crop);
  EXPECT_TRUE(ed.scene() == reference.scene());
}

// In the time-track panel the lasso works in the time plane (reference
// seconds, track rows) and makes a time cage: make_cage with domain time.
TEST(CrowdEditorLasso, InTheTimePanelMakesATimeCage) {
  CrowdEditor ed = laid_out(walkers());
  const std::vector<Vec2> rows01 = {{0.2, -0.4}, {1.0, -0.4}, {1.8, -0.4}, {1.8, 1.4}, {1.0, 1.4}, {0.2, 1.4}};
  lasso(ed, rows01, 0, crowd::CageDomain::time);
  ASSERT_EQ(ed.scene().cages.size(), 1u) << ed.message();
  EXPECT_EQ(ed.scene().cages[0].domain, crowd::CageDomain::time);
  const auto* op = std::get_if<crowd::MakeCageOp>(&ed.session().history().back());
  ASSERT_NE(op, nullptr);
  EXPECT_EQ(op->domain, crowd::CageDomain::time);
  ASSERT_EQ(op->lasso.size(), rows01.size());
  for (std::size_t k = 0; k < rows01.size(); ++k) expect_near(op->lasso[k], rows01[k], 1e-9, "lasso point");
  crowd::EditSession reference(walkers());
  reference.apply(*op);
  EXPECT_TRUE(ed.scene() == reference.scene());
  // With a space cage selected, a Shift- (or Alt-) lasso in the time panel
  // is refused: its (seconds, row) points are not metres.
  lasso(ed, kNorth);
  ASSERT_EQ(ed.scene().cages.size(), 2u) << ed.message();
  const crowd::Scene before = ed.scene();
  lasso(ed, {{0.2, -0.4}, {1.8, -0.4}, {1.8, 0.3}, {0.2, 0.3}}, gui::kShift, crowd::CageDomain::time);
  EXPECT_TRUE(ed.message_is_error());
  EXPECT_NE(ed.message().find("append: the selected cage is a space cage"), std::string::npos) << ed.message();
  EXPECT_TRUE(ed.scene() == before);
}

// ---- drag ----

// A select-tool drag of a vertex records drag (one step, open), one move
// per further mouse move and a release; the vertex follows the mouse; the
// history replays through the script format to the same scene; one timing
// entry per mouse move.
TEST(CrowdEditorDrag, RecordsDragMovesReleaseAndReplaysToTheSameScene) {
  CrowdEditor ed = south_cage_editor();
  const std::size_t before = ed.session().history().size();
  const int vertex = 2;
  const Vec2 v0 = ed.scene().cages[0].boundary[vertex];
  const int n = 6;
  const Vec2 step{0.03, 0.02};

  ed.set_tool(Tool::select);
  ed.mouse_down(ed.view().to_screen(v0), gui::kLeft);
  EXPECT_FALSE(ed.dragging());  // nothing yet: a click would not drag
  Vec2 last{};
  for (int k = 1; k <= n; ++k) {
    last = v0 + static_cast<double>(k) * step;
    ed.mouse_move(ed.view().to_screen(last));
    EXPECT_TRUE(ed.dragging()) << k;
  }
  // Before the release the dragged vertex sits at the mouse up to the solve's handle residual.
  const double residual = ed.last_report().handle_residual;
  EXPECT_LT(residual, 0.01);
  EXPECT_LE(norm(ed.scene().cages[0].boundary[vertex] - last), residual + 1e-6);
  ed.mouse_up(ed.view().to_screen(last), gui::kLeft);
  EXPECT_FALSE(ed.dragging());

  const auto& h = ed.session().history();
  ASSERT_EQ(h.size(), before + 1 + (n - 1) + 1);
  const auto* drag = std::get_if<crowd::DragOp>(&h[before]);
  ASSERT_NE(drag, nullptr);
  EXPECT_EQ(drag->cage, 0);
  EXPECT_EQ(drag->steps, 1);
  EXPECT_FALSE(drag->release);
  ASSERT_EQ(drag->handles.size(), 1u);
  EXPECT_EQ(drag->handles[0].vertex, vertex);
  EXPECT_FALSE(drag->handles[0].relative);
  expect_near(drag->handles[0].value, v0 + step, 1e-9, "drag target");
  for (int k = 2; k <= n; ++k) {
    const auto* move = std::get_if<crowd::MoveOp>(&h[before + static_cast<std::size_t>(k) - 1]);
    ASSERT_NE(move, nullptr) << k;
    ASSERT_EQ(move->to.size(), 1u);
    expect_near(move->to[0], v0 + static_cast<double>(k) * step, 1e-9, "move target");
  }
  EXPECT_TRUE(std::holds_alternative<crowd::ReleaseOp>(h.back()));
  EXPECT_FALSE(ed.last_report().snapback);  // a small drag: the release keeps the vertex where it was
  expect_near(ed.scene().cages[0].boundary[vertex], last, 0.01, "vertex after release");

  crowd::EditSession replay(walkers());
  for (const auto& o : crowd::parse_ops(crowd::ops_to_json(h), "history.json")) replay.apply(o.op);
  EXPECT_EQ(crowd::scene_to_json(replay.scene()), crowd::scene_to_json(ed.scene()));

  for (const std::vector<double>* ms : {&ed.move_ms(), &ed.solve_ms(), &ed.multiply_ms()})
    EXPECT_EQ(ms->size(), static_cast<std::size_t>(n));  // one per mouse move
}

// A click on a vertex without motion selects its cage and records nothing.
TEST(CrowdEditorDrag, ClickOnAVertexWithoutMotionRecordsNoDrag) {
  CrowdEditor ed = south_cage_editor();
  const crowd::Scene before = ed.scene();
  const std::size_t ops = ed.session().history().size();
  ed.set_tool(Tool::select);
  click(ed, {-3, 2});  // outside every cage: deselects
  EXPECT_EQ(ed.selected_cage(), -1);
  click(ed, ed.scene().cages[0].boundary[1]);
  EXPECT_EQ(ed.selected_cage(), 0);
  EXPECT_FALSE(ed.dragging());
  EXPECT_EQ(ed.session().history().size(), ops);
  EXPECT_TRUE(ed.scene() == before);
  EXPECT_TRUE(ed.move_ms().empty());
}

// ---- pins ----

// Shift+click on a vertex with the select tool pins it; the pin holds
// (within 1 cm) while another vertex is dragged.
TEST(CrowdEditorPins, ShiftClickPinsAVertexAndItHoldsDuringADrag) {
  CrowdEditor ed = south_cage_editor();
  const int a = 0;
  const Vec2 pinned = ed.scene().cages[0].boundary[a];
  ed.set_tool(Tool::select);
  click(ed, pinned, gui::kShift);
  const auto* pin = std::get_if<crowd::PinOp>(&ed.session().history().back());
  ASSERT_NE(pin, nullptr) << ed.message();
  EXPECT_EQ(pin->cage, 0);
  EXPECT_EQ(pin->at.vertex, a);
  ASSERT_EQ(ed.pinned_points().size(), 1u);
  EXPECT_EQ(ed.pinned_points()[0], pinned);

  // Without the pin a one-handle drag would move the whole cage along.
  const int b = static_cast<int>(ed.scene().cages[0].boundary.size()) / 2;
  const Vec2 b0 = ed.scene().cages[0].boundary[static_cast<std::size_t>(b)];
  const Vec2 to = drag_vertex(ed, 0, b, {0.03, 0.03}, 5);
  ASSERT_TRUE(std::holds_alternative<crowd::ReleaseOp>(ed.session().history().back())) << ed.message();
  EXPECT_LT(norm(ed.scene().cages[0].boundary[static_cast<std::size_t>(b)] - to), 0.02);
  EXPECT_GT(norm(ed.scene().cages[0].boundary[static_cast<std::size_t>(b)] - b0), 0.15);
  EXPECT_LT(norm(ed.scene().cages[0].boundary[a] - pinned), 0.01);
  ASSERT_EQ(ed.pinned_points().size(), 1u);
  EXPECT_LT(norm(ed.pinned_points()[0] - pinned), 0.01);
}

// A click with the pin tool pins the vertex under the mouse; a click on
// nothing pinnable is an error that records nothing.
TEST(CrowdEditorPins, PinToolClickPinsTheVertexUnderTheMouse) {
  CrowdEditor ed = south_cage_editor();
  ASSERT_TRUE(ed.key("p"));
  const Vec2 v = ed.scene().cages[0].boundary[3];
  click(ed, v);
  const auto* pin = std::get_if<crowd::PinOp>(&ed.session().history().back());
  ASSERT_NE(pin, nullptr) << ed.message();
  EXPECT_EQ(pin->at.vertex, 3);
  ASSERT_EQ(ed.pinned_points().size(), 1u);
  EXPECT_EQ(ed.pinned_points()[0], v);
  const std::size_t ops = ed.session().history().size();
  click(ed, {-3, 2});
  EXPECT_TRUE(ed.message_is_error());
  EXPECT_EQ(ed.session().history().size(), ops);
}

// ---- keys ----

// Ctrl+Z restores the exact previous scene; Ctrl+Shift+Z and Ctrl+Y redo.
TEST(CrowdEditorKeys, UndoAndRedoChords) {
  CrowdEditor ed = laid_out(walkers());
  const crowd::Scene empty = ed.scene();
  lasso(ed, kSouth);
  const crowd::Scene one = ed.scene();
  ASSERT_FALSE(one == empty);
  EXPECT_TRUE(ed.key("ctrl+z"));
  EXPECT_TRUE(ed.scene() == empty);
  EXPECT_TRUE(ed.key("ctrl+shift+z"));
  EXPECT_TRUE(ed.scene() == one);
  EXPECT_TRUE(ed.key("ctrl+z"));
  EXPECT_TRUE(ed.key("ctrl+y"));
  EXPECT_TRUE(ed.scene() == one);
  EXPECT_TRUE(ed.key("ctrl+y"));  // nothing left to redo: bound, but an error
  EXPECT_TRUE(ed.message_is_error());
  EXPECT_TRUE(ed.scene() == one);
}

// Single letters switch tools; unbound chords return false and change nothing.
TEST(CrowdEditorKeys, LettersSwitchToolsAndUnknownChordsAreRefused) {
  CrowdEditor ed = laid_out(walkers());
  for (const auto& [chord, tool] :
       {std::pair{"l", Tool::lasso}, {"c", Tool::cut}, {"p", Tool::pin}, {"s", Tool::select}}) {
    EXPECT_TRUE(ed.key(chord)) << chord;
    EXPECT_EQ(ed.tool(), tool) << chord;
  }
  for (const char* chord : {"x", "ctrl+q", "shift+l", "", "L"}) EXPECT_FALSE(ed.key(chord)) << chord;
  EXPECT_EQ(ed.tool(), Tool::select);
  EXPECT_TRUE(ed.session().history().empty());
}

// Delete removes the selected cage (as the op delete_cage).
TEST(CrowdEditorKeys, DeleteRemovesTheSelectedCage) {
  CrowdEditor ed = south_cage_editor();
  lasso(ed, kNorth);
  ASSERT_EQ(ed.scene().cages.size(), 2u) << ed.message();
  ASSERT_EQ(ed.selected_cage(), 1);
  const crowd::CageShape kept = ed.scene().cages[0];
  EXPECT_TRUE(ed.key("delete"));
  ASSERT_EQ(ed.scene().cages.size(), 1u);
  EXPECT_TRUE(ed.scene().cages[0] == kept);
  EXPECT_EQ(crowd::op_name(ed.session().history().back()), "delete_cage");
  EXPECT_EQ(ed.selected_cage(), -1);
  // Deleting a cage that is not the last one leaves nothing selected (the
  // later cages moved down), so a second Delete does not remove another.
  lasso(ed, kNorth);
  ed.set_tool(Tool::select);
  click(ed, {1.525, 0.3});  // inside cage 0 of 2
  ASSERT_EQ(ed.selected_cage(), 0);
  ed.key("delete");
  EXPECT_EQ(ed.selected_cage(), -1);
  EXPECT_EQ(ed.scene().cages.size(), 1u);
  EXPECT_TRUE(ed.key("delete"));
  EXPECT_TRUE(ed.message_is_error());
  EXPECT_EQ(ed.scene().cages.size(), 1u);
}

// Ctrl+S writes the scene file atomically; it loads back equal to the
// scene; modified() clears, and the next edit sets it again.
TEST(CrowdEditorKeys, CtrlSSavesTheSceneAndClearsModified) {
  test::ScratchDir dir("gui-save");
  const std::string path = dir.file("scene.json");
  CrowdEditor ed = south_cage_editor({}, path);
  EXPECT_TRUE(ed.modified());
  EXPECT_TRUE(ed.key("ctrl+s"));
  EXPECT_FALSE(ed.message_is_error()) << ed.message();
  ASSERT_TRUE(std::filesystem::exists(path));
  EXPECT_TRUE(crowd::load_scene(path) == ed.scene());
  EXPECT_FALSE(ed.modified());
  for (const auto& e : std::filesystem::directory_iterator(dir.path()))  // no temporary left beside it
    EXPECT_EQ(e.path().filename().string(), "scene.json");
  lasso(ed, kNorth);
  ASSERT_EQ(ed.scene().cages.size(), 2u);
  EXPECT_TRUE(ed.modified());
  // Without a file name, saving is an error.
  CrowdEditor unnamed = laid_out(walkers());
  EXPECT_FALSE(unnamed.save());
  EXPECT_TRUE(unnamed.message_is_error());
}

// ---- autosave ----

// The side file is written only when the scene changed and the interval
// passed since the last autosave (the first tick starts the clock).
TEST(CrowdEditorAutosave, WritesTheSideFileAfterTheIntervalWhenChanged) {
  test::ScratchDir dir("gui-autosave");
  gui::EditorOptions opt;
  opt.autosave_path = dir.file("scene.autosave.json");
  opt.autosave_interval_s = 30;
  CrowdEditor ed = laid_out(walkers(), dir.file("scene.json"), opt);
  EXPECT_FALSE(ed.tick(0));
  lasso(ed, kSouth);
  ASSERT_EQ(ed.scene().cages.size(), 1u);
  EXPECT_FALSE(ed.tick(10));
  EXPECT_FALSE(std::filesystem::exists(opt.autosave_path));
  EXPECT_TRUE(ed.tick(31));
  ASSERT_TRUE(std::filesystem::exists(opt.autosave_path));
  EXPECT_TRUE(crowd::load_scene(opt.autosave_path) == ed.scene());
  EXPECT_FALSE(std::filesystem::exists(dir.file("scene.json")));  // autosave is not save
  std::filesystem::remove(opt.autosave_path);
  EXPECT_FALSE(ed.tick(62));  // no change since
  EXPECT_FALSE(std::filesystem::exists(opt.autosave_path));
}

// The side file is named after the scene file.
TEST(CrowdEditorAutosave, SideFileNameBesideTheScene) {
  EXPECT_EQ(gui::autosave_path_for("a/b.json"), "a/b.autosave.json");
}

// ---- selection and cage commands ----

// A click inside a cage selects it, Ctrl+click sets the second one; merge
// leaves one cage fewer holding both; convert turns it into a time cage.
TEST(CrowdEditorSelection, ClickSelectsCtrlClickSecondThenMergeAndConvert) {
  CrowdEditor ed = south_cage_editor();
  lasso(ed, kNorth);
  ASSERT_EQ(ed.scene().cages.size(), 2u) << ed.message();
  const Vec2 in_south{1.525, 0.3}, in_north{1.525, 4.3};  // inside, away from path points and vertices
  ASSERT_TRUE(crowd::point_in_polygon(ed.scene().cages[0].boundary, in_south));
  ASSERT_TRUE(crowd::point_in_polygon(ed.scene().cages[1].boundary, in_north));
  ed.set_tool(Tool::select);
  click(ed, in_south);
  EXPECT_EQ(ed.selected_cage(), 0);
  EXPECT_EQ(ed.second_cage(), -1);
  click(ed, in_north, gui::kCtrl);
  EXPECT_EQ(ed.selected_cage(), 0);
  EXPECT_EQ(ed.second_cage(), 1);

  ASSERT_TRUE(ed.merge_selected_cages()) << ed.message();
  ASSERT_EQ(ed.scene().cages.size(), 1u);
  EXPECT_EQ(crowd::op_name(ed.session().history().back()), "merge");
  EXPECT_TRUE(crowd::point_in_polygon(ed.scene().cages[0].boundary, {1.5, 0}));
  EXPECT_TRUE(crowd::point_in_polygon(ed.scene().cages[0].boundary, {1.5, 4}));
  EXPECT_EQ(ed.selected_cage(), 0);
  EXPECT_EQ(ed.second_cage(), -1);

  ASSERT_TRUE(ed.convert_selected_cage()) << ed.message();
  EXPECT_EQ(ed.scene().cages[0].domain, crowd::CageDomain::time);
  EXPECT_EQ(crowd::op_name(ed.session().history().back()), "convert");
}

// Commands without the selection they need fail with a clear message and
// leave the scene and the history alone.
TEST(CrowdEditorSelection, CommandsWithoutASelectionFailClearly) {
  CrowdEditor ed = south_cage_editor();
  ed.set_tool(Tool::select);
  click(ed, {-3, 2});  // outside every cage: deselects
  ASSERT_EQ(ed.selected_cage(), -1);
  const crowd::Scene before = ed.scene();
  const std::size_t ops = ed.session().history().size();
  EXPECT_FALSE(ed.merge_selected_cages());
  EXPECT_TRUE(ed.message_is_error());
  EXPECT_NE(ed.message().find("merge: select a cage"), std::string::npos) << ed.message();
  EXPECT_FALSE(ed.convert_selected_cage());
  EXPECT_NE(ed.message().find("convert"), std::string::npos) << ed.message();
  EXPECT_FALSE(ed.delete_selected_cage());
  EXPECT_NE(ed.message().find("delete"), std::string::npos) << ed.message();
  EXPECT_TRUE(ed.scene() == before);
  EXPECT_EQ(ed.session().history().size(), ops);
  // Only one cage selected: merge still needs a second one.
  click(ed, {1.525, 0.3});
  ASSERT_EQ(ed.selected_cage(), 0);
  EXPECT_FALSE(ed.merge_selected_cages());
  EXPECT_TRUE(ed.message_is_error());
  EXPECT_TRUE(ed.scene() == before);
}

// ---- playback ----

// characters_now() interpolates the paths at the current time and leaves
// out characters that have not started (or have ended).
TEST(CrowdEditorPlayback, CharactersNowInterpolatesTheLivingCharacters) {
  CrowdEditor ed = laid_out(walkers());
  EXPECT_DOUBLE_EQ(ed.start_time(), 0);
  EXPECT_DOUBLE_EQ(ed.duration(), 89.0 / 30);  // frames 0 … 89
  ed.set_time(0.5);                            // frame 15: the late character starts at 30
  auto now = ed.characters_now();
  ASSERT_EQ(now.size(), 2u);
  EXPECT_EQ(now[0].first, 0);
  EXPECT_EQ(now[1].first, 1);
  expect_near(now[0].second, {0.75, 0}, 1e-12);
  expect_near(now[1].second, {0.75, 0.6}, 1e-12);
  ed.set_time(37.5 / 30);  // frame 37.5: between points
  now = ed.characters_now();
  ASSERT_EQ(now.size(), 3u);
  expect_near(now[0].second, {0.05 * 37.5, 0}, 1e-9);
  expect_near(now[2].second, {0.05 * 7.5, 4}, 1e-9);
  ed.set_time(80.0 / 30);  // the first two have ended at frame 59
  now = ed.characters_now();
  ASSERT_EQ(now.size(), 1u);
  EXPECT_EQ(now[0].first, 2);
  expect_near(now[0].second, {0.05 * 50, 4}, 1e-9);
}

// advance() moves time only when playing (at `speed`) and wraps at the end.
TEST(CrowdEditorPlayback, AdvanceOnlyWhenPlayingAndWrapsAtTheEnd) {
  CrowdEditor ed = laid_out(walkers());
  ed.set_time(1.0);
  ed.advance(0.5);
  EXPECT_DOUBLE_EQ(ed.time(), 1.0);
  EXPECT_TRUE(ed.key("space"));
  EXPECT_TRUE(ed.playing);
  ed.advance(0.5);
  EXPECT_DOUBLE_EQ(ed.time(), 1.5);
  ed.speed = 2;
  ed.advance(0.25);
  EXPECT_DOUBLE_EQ(ed.time(), 2.0);
  ed.speed = 1;
  ed.advance(1.5);  // 3.5 s, past the end at 89/30 s
  EXPECT_NEAR(ed.time(), 3.5 - 89.0 / 30, 1e-12);
  EXPECT_GE(ed.time(), ed.start_time());
  EXPECT_LE(ed.time(), ed.start_time() + ed.duration());
  ed.set_time(100);  // set_time clamps to the scene
  EXPECT_DOUBLE_EQ(ed.time(), ed.duration());
}

// ---- time tracks ----

// In the time panel, off the time cages, the select tool drags a track to
// another row: one move_track op, the track order changes, undo restores it.
TEST(CrowdEditorTracks, DraggingATrackMovesItToTheRowUnderTheMouse) {
  CrowdEditor ed = laid_out(walkers());
  ed.set_tool(Tool::select);
  const View2D& tv = ed.time_view();
  // Character 0's track (row 0) at 1 s, dropped on row 2.
  ed.mouse_down(tv.to_screen({1.0, 0.0}), gui::kLeft);
  ed.mouse_move(tv.to_screen({1.0, 1.2}));
  EXPECT_EQ(ed.dragged_track(), 0);
  EXPECT_EQ(ed.dragged_track_row(), 1);
  ed.mouse_move(tv.to_screen({1.0, 2.1}));
  ed.mouse_up(tv.to_screen({1.0, 2.1}), gui::kLeft);
  EXPECT_EQ(ed.dragged_track(), -1);
  ASSERT_FALSE(ed.message_is_error()) << ed.message();
  EXPECT_EQ(crowd::op_name(ed.session().history().back()), "move_track");
  EXPECT_EQ(ed.scene().track_order, (std::vector<int>{1, 2, 0}));
  EXPECT_EQ(ed.track_rows(), (std::vector<int>{2, 0, 1}));
  EXPECT_EQ(ed.scene().track_row(0), 2);
  // Dropped on its own row: no op.
  const std::size_t ops = ed.session().history().size();
  ed.mouse_down(tv.to_screen({1.0, 2.0}), gui::kLeft);
  ed.mouse_up(tv.to_screen({1.0, 2.0}), gui::kLeft);
  EXPECT_EQ(ed.session().history().size(), ops);
  EXPECT_TRUE(ed.key("ctrl+z"));
  EXPECT_TRUE(ed.scene().track_order.empty());
  EXPECT_EQ(ed.track_rows(), (std::vector<int>{0, 1, 2}));
}

// ---- clip tools ----

// Ctrl+C then Ctrl+V pastes the selected cage's walkers with their centre
// at the mouse, selects the new cage, and every step is an op of the
// history that undo takes back; "[" rotates the selection's contents.
TEST(CrowdEditorClipTools, CopyPasteAtTheMouseRotateAndUndo) {
  CrowdEditor ed = south_cage_editor();
  ed.set_tool(Tool::select);
  click(ed, {1.525, 0.3});
  ASSERT_EQ(ed.selected_cage(), 0);
  EXPECT_TRUE(ed.key("ctrl+v"));  // bound, but nothing is on the clipboard yet
  EXPECT_TRUE(ed.message_is_error());
  EXPECT_NE(ed.message().find("copy a cage first"), std::string::npos) << ed.message();
  ASSERT_TRUE(ed.copy_selected_cage()) << ed.message();
  EXPECT_EQ(ed.session().clipboard().characters.size(), 2u);
  const Vec2 mouse{1.5, 2.2};
  ed.mouse_move(ed.view().to_screen(mouse));
  ASSERT_TRUE(ed.key("ctrl+v"));
  ASSERT_EQ(ed.scene().characters.size(), 5u) << ed.message();
  EXPECT_EQ(ed.selected_cage(), 1);
  Vec2 centre;
  int n = 0;
  for (int c = 3; c < 5; ++c)
    for (const Vec2& p : ed.scene().characters[static_cast<std::size_t>(c)].path) centre = centre + p, ++n;
  expect_near((1.0 / n) * centre, mouse, 1e-9, "pasted centroid");
  EXPECT_EQ(crowd::op_name(ed.session().history().back()), "paste");

  const Vec2 before = ed.scene().characters[3].path.back();
  ASSERT_TRUE(ed.rotate_selected_cage(15)) << ed.message();
  EXPECT_EQ(crowd::op_name(ed.session().history().back()), "transform");
  EXPECT_GT(base::norm(ed.scene().characters[3].path.back() - before), 0.3);  // 15° about the centre, 1.5 m out
  ed.undo();
  ed.undo();
  EXPECT_EQ(ed.scene().characters.size(), 3u);
}
