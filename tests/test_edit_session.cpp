// Edit scripts and the edit session: ops parse with clear errors, replay
// is deterministic, undo restores the exact previous scene, failed ops
// leave the scene unchanged.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "crowd/cage.h"
#include "crowd/edit_ops.h"
#include "crowd/edit_session.h"
#include "crowd/polygon.h"
#include "crowd/scene_json.h"
#include "crowd/snapback.h"

using namespace troupe::crowd;

namespace {

// Four characters walking along +x in two pairs, each pair interacting
// every 10 frames.
Scene pairs() {
  Scene s;
  for (int c = 0; c < 4; ++c) {
    Character ch;
    ch.id = 10 + c;
    for (int k = 0; k < 90; ++k) {
      ch.path.push_back({0.1 * k, c * 1.2 + 0.1 * std::sin(0.1 * k)});
      ch.time.push_back(k / 30.0);
    }
    s.characters.push_back(ch);
  }
  for (int pair : {0, 2})
    for (int k = 0; k < 90; k += 10) {
      SpatialInteraction it;
      EXPECT_TRUE(exact_spatial_interaction(s, pair, k, pair + 1, k, it));
      s.spatial.push_back(it);
      s.temporal.push_back({pair, k, pair + 1, k, 0});
    }
  validate(s);
  return s;
}

const char* kScript = R"({"format": "troupe-ops", "version": 1, "ops": [
  {"op": "make_cage", "characters": [10, 11], "margin": 0.8},
  {"op": "pin", "cage": 0, "vertex": 0},
  {"op": "drag", "cage": 0, "handles": [{"point": [11, 60], "by": [0.3, 0.6]}], "steps": 8},
  {"op": "make_cage", "domain": "time", "characters": [12, 13], "margin": 0.3},
  {"op": "time_drag", "cage": 1, "handles": [{"point": [12, 45], "by": 0.4}], "steps": 4}
]})";

}  // namespace

TEST(EditOps, ParseAndWriteBackTheSameOps) {
  const auto ops = parse_ops(kScript, "edit.json");
  ASSERT_EQ(ops.size(), 5u);
  EXPECT_EQ(op_name(ops[2].op), "drag");
  EXPECT_EQ(ops[2].line, 4);
  std::vector<EditOp> plain;
  for (const auto& o : ops) plain.push_back(o.op);
  const auto again = parse_ops(ops_to_json(plain), "again.json");
  ASSERT_EQ(again.size(), plain.size());
  for (std::size_t k = 0; k < plain.size(); ++k) EXPECT_TRUE(again[k].op == plain[k]) << k;
}

TEST(EditOps, RejectBadScriptsNamingLineAndOp) {
  const auto message = [](const char* text) {
    try {
      parse_ops(text, "bad.json");
    } catch (const troupe::base::Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("[{\"op\": \"teleport\"}]").find("unknown op \"teleport\""), std::string::npos);
  const std::string steps = message(
      "[\n{\"op\": \"release\"},\n{\"op\": \"drag\", \"cage\": 0, \"steps\": 0,\n \"handles\": [{\"vertex\": 1, "
      "\"to\": [0, 0]}]}]");
  EXPECT_NE(steps.find("bad.json:3"), std::string::npos) << steps;
  EXPECT_NE(steps.find("[1].steps: must be from 1 to 10000, got 0"), std::string::npos) << steps;
  EXPECT_NE(message("[{\"op\": \"drag\", \"cage\": 0, \"handles\": [{\"vertex\": 1}]}]").find("\"to\" or \"by\""),
            std::string::npos);
  EXPECT_NE(message("[{\"op\": \"make_cage\", \"lasso\": [[0, 0], [1, 0], [1, 1]], \"colour\": 2}]")
                .find("unknown key \"colour\""),
            std::string::npos);
  EXPECT_NE(message("{\"format\": \"troupe-ops\", \"version\": 1, \"ops\": [{\"op\": \"undo\",}]}").find("bad.json:1"),
            std::string::npos);
  EXPECT_NE(message("[{\"op\": \"drag\", \"cage\": 0, \"handles\": [{\"vertex\": 1, \"to\": [1e999, 0]}]}]"),
            "no error");
}

TEST(EditSession, ReplayingAScriptIsDeterministicBitForBit) {
  const auto ops = parse_ops(kScript, "edit.json");
  std::string first;
  for (int run = 0; run < 2; ++run) {
    EditSession session(pairs());
    for (const auto& o : ops) session.apply(o.op);
    const std::string json = scene_to_json(session.scene());
    if (run == 0)
      first = json;
    else
      EXPECT_EQ(json, first);
  }
}

TEST(EditSession, DragMovesTheCagedPairKeepsInteractionsAndPins) {
  const Scene start = pairs();
  EditSession session(start);
  const auto ops = parse_ops(kScript, "edit.json");
  session.apply(ops[0].op);
  ASSERT_EQ(session.scene().cages.size(), 1u);
  const Vec2 pinned = session.scene().cages[0].boundary[0];
  session.apply(ops[1].op);
  const OpReport r = session.apply(ops[2].op);
  EXPECT_EQ(r.enclosed_points, 180);
  EXPECT_EQ(r.interactions, 9);
  EXPECT_LT(r.interaction_residual_m, 0.01);
  EXPECT_GT(r.moved_points, 50);
  const Scene& s = session.scene();
  EXPECT_GT(norm(s.characters[1].path[60] - start.characters[1].path[60]), 0.3);
  EXPECT_LT(norm(s.cages[0].boundary[0] - pinned), 0.02);  // the pin held
  for (int c : {2, 3})                                     // characters outside the cage did not move
    EXPECT_EQ(s.characters[c].path, start.characters[c].path);
}

TEST(EditSession, TimeDragKeepsTracksMonotoneAndSynchronised) {
  const Scene start = pairs();
  EditSession session(start);
  const auto ops = parse_ops(kScript, "edit.json");
  session.apply(ops[3].op);  // a time cage around characters 12 and 13
  HandleSpec h;
  h.character = 12, h.index = 45, h.relative = true, h.value = {0.4, 0};
  const OpReport r = session.apply(TimeDragOp{0, {h}, 4, true});
  EXPECT_GT(r.enclosed_points, 100);
  EXPECT_LT(r.sync_residual_s, 1e-3);
  const Scene& s = session.scene();
  EXPECT_GT(s.characters[2].time[45] - start.characters[2].time[45], 0.1);
  for (const auto& c : s.characters)
    for (std::size_t k = 1; k < c.time.size(); ++k) ASSERT_GT(c.time[k], c.time[k - 1]);
  for (const auto& it : s.temporal)
    EXPECT_NEAR(s.characters[it.a].time[it.i], s.characters[it.b].time[it.j] + it.g, 1e-3);
  EXPECT_EQ(s.characters[0].time, start.characters[0].time);
  for (std::size_t c = 0; c < 4; ++c) EXPECT_EQ(s.characters[c].path, start.characters[c].path);  // time only
}

TEST(EditSession, UndoRestoresTheExactPreviousSceneAndRedoTheNext) {
  EditSession session(pairs());
  const auto ops = parse_ops(kScript, "edit.json");
  session.apply(ops[0].op);
  session.apply(ops[1].op);
  const Scene before = session.scene();
  session.apply(ops[2].op);
  const Scene after = session.scene();
  ASSERT_FALSE(after == before);
  session.apply(UndoOp{});
  EXPECT_TRUE(session.scene() == before);
  EXPECT_EQ(scene_to_json(session.scene()), scene_to_json(before));
  session.apply(RedoOp{});
  EXPECT_TRUE(session.scene() == after);
  for (int k = 0; k < 3; ++k) session.apply(UndoOp{});
  EXPECT_TRUE(session.scene() == pairs());
  EXPECT_THROW(session.apply(UndoOp{}), troupe::base::Error);
  EXPECT_EQ(session.history().size(), 8u);  // 3 ops, 1 undo, 1 redo, 3 undos; the failed undo is not kept
}

TEST(EditSession, AnOpenDragShowsItsDeformationAndUndoCancelsIt) {
  EditSession session(pairs());
  const auto ops = parse_ops(kScript, "edit.json");
  session.apply(ops[0].op);
  const Scene before = session.scene();
  HandleSpec h;
  h.vertex = 2, h.relative = true, h.value = {0.5, 0.5};
  session.apply(DragOp{0, {h}, 3, false});
  EXPECT_TRUE(session.drag_open());
  EXPECT_FALSE(session.scene() == before);
  EXPECT_THROW(session.apply(MakeCageOp{}), troupe::base::Error);  // a drag is open
  session.apply(UndoOp{});
  EXPECT_FALSE(session.drag_open());
  EXPECT_TRUE(session.scene() == before);
  session.apply(DragOp{0, {h}, 3, false});
  const OpReport r = session.apply(ReleaseOp{});
  EXPECT_EQ(r.op, "release");
  EXPECT_FALSE(session.drag_open());
  EXPECT_FALSE(session.scene() == before);
}

TEST(EditSession, MouseMovesOfAnOpenDragReplayBitForBit) {
  // A gesture as an interactive editor records it: open the drag (one
  // step towards the first mouse position), one move per further mouse
  // position, release.
  const auto ops = parse_ops(kScript, "edit.json");
  EditSession live(pairs());
  live.apply(ops[0].op);
  live.apply(ops[1].op);  // a pin: it stays where it is during the moves
  const Vec2 pinned = live.scene().cages[0].boundary[0];
  HandleSpec h;
  h.vertex = 3, h.value = live.scene().cages[0].boundary[3] + Vec2{0.05, 0.02};
  live.apply(DragOp{0, {h}, 1, false});
  Vec2 at = h.value;
  Scene previous = live.scene();
  for (int k = 0; k < 12; ++k) {
    at = at + Vec2{0.04, 0.03 * std::cos(0.5 * k)};
    const OpReport r = live.apply(MoveOp{{at}});
    EXPECT_EQ(r.op, "move");
    EXPECT_TRUE(live.drag_open());
    EXPECT_LT(r.handle_residual, 0.01) << k;
    EXPECT_FALSE(live.scene() == previous) << k;  // every move shows
    EXPECT_LT(norm(live.scene().cages[0].boundary[0] - pinned), 0.01) << k;
    previous = live.scene();
  }
  const Scene before_release = live.scene();
  live.apply(ReleaseOp{});
  EXPECT_FALSE(live.drag_open());
  validate(live.scene());
  // The history (drag, 12 moves, release, …) replays to the same scene,
  // through the script format.
  ASSERT_EQ(live.history().size(), 2u + 1u + 12u + 1u);
  const auto replay_ops = parse_ops(ops_to_json(live.history()), "history.json");
  EditSession replay(pairs());
  for (const auto& o : replay_ops) replay.apply(o.op);
  EXPECT_EQ(scene_to_json(replay.scene()), scene_to_json(live.scene()));
  // Undo takes the whole gesture back.
  live.apply(UndoOp{});
  EditSession fresh(pairs());
  fresh.apply(ops[0].op);
  fresh.apply(ops[1].op);
  EXPECT_TRUE(live.scene() == fresh.scene());
  EXPECT_FALSE(before_release == fresh.scene());
}

TEST(EditSession, MovesNeedAnOpenDragAndOneTargetPerDraggedHandle) {
  EditSession session(pairs());
  const auto ops = parse_ops(kScript, "edit.json");
  session.apply(ops[0].op);
  const Scene before = session.scene();
  const auto message = [&](const EditOp& op) {
    try {
      session.apply(op);
    } catch (const troupe::base::Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(MoveOp{{{1, 1}}}).find("move: no drag is open"), std::string::npos);
  HandleSpec h;
  h.vertex = 2, h.relative = true, h.value = {0.1, 0};
  session.apply(DragOp{0, {h}, 1, false});
  const Scene open = session.scene();
  EXPECT_NE(message(MoveOp{{{1, 1}, {2, 2}}}).find("1 dragged handle, got 2 targets"), std::string::npos);
  EXPECT_NE(message(MoveOp{{{std::nan(""), 1}}}).find("not finite"), std::string::npos);
  EXPECT_TRUE(session.scene() == open);
  EXPECT_THROW(parse_ops("[{\"op\": \"move\", \"to\": []}]", "m.json"), troupe::base::ParseError);
}

TEST(EditSession, MoveTrackPutsOneTrackAtARowAndKeepsTheOthersInOrder) {
  EditSession session(pairs());
  session.apply(MoveTrackOp{13, 0});  // the last character to the first row
  EXPECT_EQ(session.scene().track_order, (std::vector<int>{3, 0, 1, 2}));
  session.apply(MoveTrackOp{10, 3});
  EXPECT_EQ(session.scene().track_order, (std::vector<int>{3, 1, 2, 0}));
  validate(session.scene());
  EXPECT_THROW(session.apply(MoveTrackOp{10, 4}), troupe::base::Error);  // past the last row
  EXPECT_THROW(session.apply(MoveTrackOp{99, 0}), troupe::base::Error);  // no such character
  EXPECT_EQ(session.scene().track_order, (std::vector<int>{3, 1, 2, 0}));
  // Through the script format and back.
  const auto again = parse_ops(ops_to_json(session.history()), "h.json");
  ASSERT_EQ(again.size(), 2u);
  EXPECT_TRUE((again[0].op == EditOp{MoveTrackOp{13, 0}}));
  EXPECT_THROW(parse_ops(R"([{"op": "move_track", "character": 10, "row": -1}])", "m.json"), troupe::base::ParseError);
}

TEST(EditSession, FailedOpsLeaveTheSceneUnchangedWithAClearMessage) {
  EditSession session(pairs());
  const auto ops = parse_ops(kScript, "edit.json");
  session.apply(ops[0].op);
  const Scene before = session.scene();
  const auto fails = [&](const EditOp& op, const std::string& needle) {
    try {
      session.apply(op);
      ADD_FAILURE() << "no error for " << op_name(op);
    } catch (const troupe::base::Error& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
    EXPECT_TRUE(session.scene() == before);
  };
  HandleSpec far;
  far.vertex = 99, far.value = {1, 1};
  fails(DragOp{0, {far}, 2, true}, "no vertex 99");
  HandleSpec ghost;
  ghost.character = 999, ghost.index = 0, ghost.value = {1, 1};
  fails(DragOp{0, {ghost}, 2, true}, "no character with id 999");
  HandleSpec outside;
  outside.character = 13, outside.index = 10, outside.value = {1, 1};
  fails(DragOp{0, {outside}, 2, true}, "not inside cage 0");
  fails(DragOp{5, {far}, 2, true}, "no cage 5");
  MakeCageOp empty;
  empty.lasso = {{100, 100}, {101, 100}, {101, 101}};
  fails(empty, "encloses no");
  fails(ReleaseOp{}, "no drag is open");
  HandleSpec absurd;
  absurd.vertex = 1, absurd.value = {1e12, -1e12};
  // An absurd drag still ends within the snapback bounds, or fails cleanly.
  try {
    const OpReport r = session.apply(DragOp{0, {absurd}, 2, true});
    EXPECT_TRUE(r.snapback);
    EXPECT_GE(r.min_ratio, 0.5 - 1e-3);
    EXPECT_LE(r.max_ratio, 2.0 + 1e-3);
    for (const auto& c : session.scene().characters)
      for (const Vec2& p : c.path) ASSERT_TRUE(std::isfinite(p.x) && std::isfinite(p.y));
  } catch (const troupe::base::Error&) {
    EXPECT_TRUE(session.scene() == before);
  }
}

// A drag far beyond the bounds with each snapback algorithm: the report
// says which ran, the sdp one gives the relaxation's lower bound, and the
// cage written into the scene has every triangulation edge within
// [0.5, 2] of its rest length, measured on the scene itself.
TEST(EditSession, SnapbackBySdpLeavesEveryCageEdgeInBoundsAndReportsItsBound) {
  const auto ops = parse_ops(kScript, "edit.json");
  HandleSpec far;
  far.character = 11, far.index = 60, far.value = {4.0, 3.0};  // "by": 5 m on a cage about 9 x 2.8 m
  OpReport reports[2];
  for (const SnapbackAlgorithm a : {SnapbackAlgorithm::admm, SnapbackAlgorithm::sdp}) {
    SessionOptions so;
    so.snapback = a;
    EditSession session(pairs(), so);
    session.apply(ops[0].op);  // make_cage around characters 10 and 11
    session.apply(ops[1].op);  // pin vertex 0
    const std::vector<Vec2> rest = session.scene().cages[0].boundary;
    const OpReport r = session.apply(DragOp{0, {far}, 8, true});
    reports[a == SnapbackAlgorithm::sdp] = r;
    const char* name = snapback_algorithm_name(a);
    ASSERT_TRUE(r.snapback) << name;
    EXPECT_GT(r.violated_edges, 0) << name;
    EXPECT_EQ(r.snapback_algorithm, name);
    const CageMesh mesh = triangulate_cage(rest);
    const std::vector<double> ratios = edge_ratios(mesh, session.scene().cages[0].boundary);
    ASSERT_EQ(ratios.size(), mesh.edges.size());
    for (double q : ratios) {
      EXPECT_GE(q, 0.5 * (1 - 1e-5)) << name;
      EXPECT_LE(q, 2.0 * (1 + 1e-5)) << name;
    }
    EXPECT_NEAR(*std::min_element(ratios.begin(), ratios.end()), r.min_ratio, 1e-9) << name;
    EXPECT_NEAR(*std::max_element(ratios.begin(), ratios.end()), r.max_ratio, 1e-9) << name;
    EXPECT_GT(r.max_ratio, 1.9) << name << ": the drag pulls the cage to its limit";
    for (const auto& c : session.scene().characters)
      for (const Vec2& p : c.path) ASSERT_TRUE(std::isfinite(p.x) && std::isfinite(p.y)) << name;
  }
  EXPECT_TRUE(std::isnan(reports[0].snapback_lower_bound));
  const OpReport& sdp = reports[1];
  ASSERT_TRUE(std::isfinite(sdp.snapback_lower_bound));
  EXPECT_GT(sdp.snapback_lower_bound, 0);
  EXPECT_GE(sdp.snapback_objective, sdp.snapback_lower_bound * (1 - 1e-6));
  // Both minimise the same problem; the relaxation is tight here, so the
  // sdp result is the optimum and ADMM's is within 1% of it.
  EXPECT_LE(sdp.snapback_objective, reports[0].snapback_objective * (1 + 1e-5));
  EXPECT_LE(reports[0].snapback_objective, sdp.snapback_lower_bound * 1.01);
}
