// Clip operations (group_clip.h, cage_transform.h, stitch.h) through the
// edit session: copy, paste with a transform, duplicate with variation,
// transform and stitch, each checked on where the points end up, the
// interactions they keep, and undo/redo and script round trips.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "base/error.h"
#include "base/math.h"
#include "crowd/edit_ops.h"
#include "crowd/edit_session.h"
#include "crowd/group_clip.h"
#include "crowd/scene_json.h"

using namespace troupe::crowd;

namespace {

// `n` characters walking along `dir` at 1.2 m/s for 3 s (90 frames),
// side by side 1.2 m apart, consecutive ones interacting every 10 frames
// (eq. 4.1 and 4.2); ids from `first_id`.
void add_group(Scene& s, long first_id, Vec2 origin, Vec2 dir, int n, double t0 = 0) {
  const int base = static_cast<int>(s.characters.size());
  const Vec2 side = troupe::base::rot90(dir);
  for (int c = 0; c < n; ++c) {
    Character ch;
    ch.id = first_id + c;
    ch.clip = "walk";
    ch.start_frame = static_cast<int>(std::lround(t0 * 30));
    for (int k = 0; k < 90; ++k) {
      ch.path.push_back(origin + (0.04 * k) * dir + (1.2 * c + 0.05 * std::sin(0.2 * k)) * side);
      ch.time.push_back(t0 + k / 30.0);
    }
    s.characters.push_back(ch);
  }
  for (int c = base; c + 1 < base + n; ++c)
    for (int k = 0; k < 90; k += 10) {
      SpatialInteraction it;
      EXPECT_TRUE(exact_spatial_interaction(s, c, k, c + 1, k, it));
      s.spatial.push_back(it);
      s.temporal.push_back({c, k, c + 1, k, 0});
    }
}

Scene two_pairs() {
  Scene s;
  add_group(s, 10, {0, 0}, {1, 0}, 2);
  add_group(s, 20, {0, 6}, {1, 0}, 2);
  validate(s);
  return s;
}

MakeCageOp cage_of(std::vector<long> ids) {
  MakeCageOp m;
  m.characters = std::move(ids);
  m.margin = 0.8;
  return m;
}

double max_temporal_residual(const Scene& s) {
  double r = 0;
  for (const TemporalInteraction& it : s.temporal)
    r = std::max(r, std::abs(s.characters[it.a].time[it.i] - s.characters[it.b].time[it.j] - it.g));
  return r;
}

std::string error_of(EditSession& session, const EditOp& op) {
  try {
    session.apply(op);
  } catch (const troupe::base::Error& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST(ClipOps, PasteMovesACopyRigidlyInSpaceAndTimeWithItsInteractions) {
  EditSession session(two_pairs());
  session.apply(cage_of({10, 11}));
  const OpReport copied = session.apply(CopyOp{0, {}});
  EXPECT_EQ(copied.clipboard_characters, 2);
  EXPECT_EQ(session.scene().characters.size(), 4u);  // copy changes nothing …
  EXPECT_TRUE(session.can_undo());                   // … and is not a step of its own
  PasteOp paste;
  paste.transform.offset = {0, 20};
  paste.transform.rotation_deg = 90;
  paste.transform.pivot = Vec2{0, 0};
  paste.transform.time_offset = 5;
  const OpReport r = session.apply(paste);
  EXPECT_EQ(r.characters_added, 2);
  const Scene& s = session.scene();
  ASSERT_EQ(s.characters.size(), 6u);
  EXPECT_EQ(s.characters[4].id, 22);  // one past the largest id
  EXPECT_EQ(s.characters[5].id, 23);
  for (int c = 0; c < 2; ++c)
    for (std::size_t k = 0; k < 90; ++k) {
      const Vec2 p = s.characters[c].path[k], q = s.characters[4 + c].path[k];
      EXPECT_NEAR(q.x, -p.y, 1e-12);
      EXPECT_NEAR(q.y, p.x + 20, 1e-12);
      EXPECT_NEAR(s.characters[4 + c].time[k], s.characters[c].time[k] + 5, 1e-12);
    }
  EXPECT_EQ(s.characters[4].start_frame, 150);
  EXPECT_EQ(s.spatial.size(), 2u * 9u + 9u);
  EXPECT_EQ(s.temporal.size(), 2u * 9u + 9u);
  EXPECT_LT(max_spatial_residual(s), 1e-9);  // eq. 4.1 is relative to the tangent: a rotation keeps it
  EXPECT_LT(max_temporal_residual(s), 1e-12);
  EXPECT_EQ(s.cages.size(), 2u);  // a cage around what came in

  session.apply(UndoOp{});
  EXPECT_EQ(session.scene().characters.size(), 4u);
  session.apply(RedoOp{});
  EXPECT_EQ(session.scene().characters.size(), 6u);
  session.apply(PasteOp{});  // the clipboard is still there: a second copy in place
  EXPECT_EQ(session.scene().characters.size(), 8u);
  EXPECT_EQ(session.scene().characters[6].path, session.scene().characters[0].path);
}

TEST(ClipOps, ACageAcrossPathsCopiesThePartsInside) {
  EditSession session(two_pairs());
  MakeCageOp m;
  m.lasso = {{1.0, -2}, {2.0, -2}, {2.0, 3}, {1.0, 3}};  // x ∈ [1, 2]: points 25 … 50 of the first pair
  m.margin = 0.01;
  session.apply(m);
  session.apply(CopyOp{0, {}});
  session.apply(PasteOp{});
  const Scene& s = session.scene();
  ASSERT_EQ(s.characters.size(), 6u);
  const Character& piece = s.characters[4];
  EXPECT_GE(piece.path.size(), 24u);
  EXPECT_LE(piece.path.size(), 28u);
  EXPECT_NEAR(piece.path.front().x, 1.0, 0.05);
  EXPECT_NEAR(piece.path.back().x, 2.0, 0.05);
  // Its first point is the source's at the same time.
  const int k = static_cast<int>(std::lround(piece.time.front() * 30));
  EXPECT_EQ(piece.path.front(), s.characters[0].path[static_cast<std::size_t>(k)]);
  EXPECT_EQ(piece.start_frame, k);
  // The interactions at frames 30, 40, 50 came along, re-indexed.
  EXPECT_EQ(s.spatial.size(), 18u + 3u);
  EXPECT_LT(max_spatial_residual(s), 1e-9);
}

TEST(ClipOps, DuplicateWithVariationJittersInteractingCharactersTogether) {
  const auto run = [](std::uint64_t seed) {
    EditSession session(two_pairs());
    session.apply(cage_of({10, 11, 20, 21}));
    session.apply(CopyOp{0, {}});
    DuplicateWithVariationOp d;
    d.transform.offset = {0, 20};
    d.variation = {0.5, 0.3, true, seed};
    session.apply(d);
    return session.scene();
  };
  const Scene a = run(7), b = run(7), c = run(8);
  EXPECT_EQ(a, b);  // deterministic in the seed
  EXPECT_NE(a, c);
  ASSERT_EQ(a.characters.size(), 8u);
  std::set<double> offsets;
  for (int k = 0; k < 4; ++k) {
    const Vec2 d = a.characters[4 + k].path[0] - a.characters[k].path[0] - Vec2{0, 20};
    EXPECT_LE(troupe::base::norm(d), 0.5 + 1e-12);
    const double dt = a.characters[4 + k].time[0] - a.characters[k].time[0];
    EXPECT_LE(std::abs(dt), 0.3 + 1e-12);
    offsets.insert(d.x);
    EXPECT_TRUE(a.characters[4 + k].clip.empty());  // vary_clip: the library picks afresh
  }
  EXPECT_EQ(offsets.size(), 2u);  // one draw per interacting pair
  EXPECT_LT(max_spatial_residual(a), 1e-9);
  EXPECT_LT(max_temporal_residual(a), 1e-9);
}

TEST(ClipOps, TransformMovesTheEnclosedCharactersAsAWholeInSpaceAndTime) {
  EditSession session(two_pairs());
  session.apply(cage_of({10, 11}));
  TransformOp t;
  t.cage = 0;
  t.transform.rotation_deg = 30;
  t.transform.scale = 1.5;
  t.transform.pivot = Vec2{1, 1};
  t.transform.offset = {3, -2};
  t.transform.time_offset = 2;
  t.transform.time_scale = 0.5;
  t.transform.time_pivot = 0.0;
  const OpReport r = session.apply(t);
  EXPECT_EQ(r.moved_points, 180);
  const Scene before = two_pairs();
  const Scene& s = session.scene();
  GroupTransform g = resolve_pivots(t.transform, {}, 0);
  for (int c = 0; c < 2; ++c)
    for (std::size_t k = 0; k < 90; ++k) {
      const Vec2 want = transform_point(g, before.characters[c].path[k]);
      EXPECT_NEAR(s.characters[c].path[k].x, want.x, 1e-4);  // float cage coordinates
      EXPECT_NEAR(s.characters[c].path[k].y, want.y, 1e-4);
      EXPECT_NEAR(s.characters[c].time[k], 2 + 0.5 * before.characters[c].time[k], 1e-12);
    }
  EXPECT_EQ(s.characters[2], before.characters[2]);  // outside the cage
  EXPECT_LT(max_spatial_residual(s), 1e-4);
  EXPECT_LT(max_temporal_residual(s), 1e-12);
  // A time cage moves in time only.
  MakeCageOp tc = cage_of({20, 21});
  tc.domain = CageDomain::time;
  tc.margin = 0.3;
  session.apply(tc);
  TransformOp bad;
  bad.cage = 1;
  bad.transform.offset = {1, 0};
  EXPECT_NE(error_of(session, bad).find("time cage, which moves in time only"), std::string::npos);
  TransformOp shift;
  shift.cage = 1;
  shift.transform.time_offset = 1.5;
  session.apply(shift);
  EXPECT_NEAR(session.scene().characters[2].time[40], before.characters[2].time[40] + 1.5, 1e-6);
  session.apply(UndoOp{});
  session.apply(UndoOp{});
  session.apply(UndoOp{});
  EXPECT_EQ(session.scene().characters, before.characters);
}

TEST(ClipOps, StitchJoinsEndsToStartsWithAContinuousTransition) {
  Scene s;
  add_group(s, 10, {0, 0}, {1, 0}, 2);          // walks +x, ends near x = 3.6 at 2.97 s
  add_group(s, 20, {20, 10}, {0, 1}, 2, 10.0);  // walks +y from t = 10 s
  validate(s);
  EditSession session(s);
  MakeCageOp ends;
  ends.lasso = {{3.0, -1}, {4.5, -1}, {4.5, 2.5}, {3.0, 2.5}};
  ends.margin = 0.01;
  session.apply(ends);
  MakeCageOp starts = cage_of({20, 21});
  starts.margin = 1.0;
  session.apply(starts);
  StitchOp st{0, 1, 1.0};
  const OpReport r = session.apply(st);
  EXPECT_EQ(r.stitched_pairs, 2);
  EXPECT_EQ(r.characters_removed, 2);
  const Scene& out = session.scene();
  ASSERT_EQ(out.characters.size(), 2u);
  for (const Character& c : out.characters) {
    EXPECT_EQ(c.path.size(), 90u + 29u + 90u);  // 1 s at 30 fps: 29 points between
    for (std::size_t k = 1; k < c.path.size(); ++k) {
      EXPECT_GT(c.time[k], c.time[k - 1]);
      const double speed = troupe::base::norm(c.path[k] - c.path[k - 1]) / (c.time[k] - c.time[k - 1]);
      EXPECT_LT(speed, 2.0) << c.id << " at " << k;  // walks on at about 1.2 m/s, no jump
    }
    // The second part heads the way the first ended (+x), not +y.
    const Vec2 d = c.path.back() - c.path[c.path.size() - 60];
    EXPECT_GT(d.x, 0.9 * troupe::base::norm(d));
    EXPECT_NEAR(c.time[119] - c.time[89], 1.0, 1e-9);
  }
  EXPECT_EQ(out.characters[0].id, 10);
  EXPECT_LT(r.handle_residual, 0.05);
  // Both groups' interactions came along; the second's still hold.
  EXPECT_EQ(out.spatial.size(), 18u);
  EXPECT_LT(max_spatial_residual(out), 0.01);
  EXPECT_LT(max_temporal_residual(out), 1e-9);
  session.apply(UndoOp{});
  EXPECT_EQ(session.scene().characters.size(), 4u);
}

TEST(ClipOps, ScriptsRoundTripAndBadClipOpsSayWhy) {
  const char* script = R"({"format": "troupe-ops", "version": 1, "ops": [
    {"op": "make_cage", "characters": [10, 11], "margin": 0.8},
    {"op": "copy", "cage": 0},
    {"op": "paste", "offset": [0, 20], "rotation_deg": 45, "pivot": [1, 2], "time_offset": 3},
    {"op": "duplicate_with_variation", "offset": [10, 0], "jitter": 0.4, "time_jitter": 0.2, "seed": 3, "vary_clip": true},
    {"op": "transform", "cage": 1, "scale": 1.2, "time_scale": 1.5},
    {"op": "stitch", "cages": [0, 2], "gap": 0.5},
    {"op": "generate", "kind": "chatting", "seed": 2, "offset": [0, 40], "time_offset": 1.5},
    {"op": "add_obstacle", "polygon": [[50, 50], [51, 50], [51, 51]]},
    {"op": "copy", "characters": [10, 20]},
    {"op": "untie", "cage": 0}
  ]})";
  const auto ops = parse_ops(script, "clip.json");
  std::vector<EditOp> plain;
  for (const auto& o : ops) plain.push_back(o.op);
  const auto again = parse_ops(ops_to_json(plain), "again.json");
  ASSERT_EQ(again.size(), plain.size());
  for (std::size_t k = 0; k < plain.size(); ++k) EXPECT_TRUE(again[k].op == plain[k]) << k;
  const auto* paste = std::get_if<PasteOp>(&plain[2]);
  ASSERT_NE(paste, nullptr);
  EXPECT_EQ(paste->transform.pivot, (Vec2{1, 2}));
  EXPECT_FALSE(paste->transform.time_pivot.has_value());

  const auto message = [](const char* text) {
    try {
      parse_ops(text, "bad.json");
    } catch (const troupe::base::Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(R"([{"op": "paste", "scale": 0}])").find("[0].scale: must be from 0.01 to 100, got 0"),
            std::string::npos);
  EXPECT_NE(message(R"([{"op": "paste", "jitter": 1}])").find("unknown key \"jitter\""), std::string::npos);
  EXPECT_NE(message(R"([{"op": "stitch", "cages": [0]}])").find("expected [from, to]"), std::string::npos);
  EXPECT_NE(message(R"([{"op": "duplicate_with_variation", "seed": -1}])").find("whole number ≥ 0"), std::string::npos);

  EditSession session(two_pairs());
  EXPECT_NE(error_of(session, PasteOp{}).find("clipboard is empty"), std::string::npos);
  EXPECT_NE(error_of(session, CopyOp{0, {}}).find("no cage 0"), std::string::npos);
  session.apply(cage_of({10, 11}));
  EXPECT_NE(error_of(session, StitchOp{0, 0, 1}).find("must differ"), std::string::npos);
  session.apply(cage_of({20, 21}));
  EXPECT_NE(error_of(session, StitchOp{0, 5, 1}).find("no cage 5"), std::string::npos);
  MakeCageOp empty;
  empty.lasso = {{1, -1}, {2, -1}, {2, 8}, {1, 8}};  // crosses the paths: no end and no start inside
  session.apply(empty);
  EXPECT_NE(error_of(session, StitchOp{2, 1, 1}).find("no path ends in cage 2"), std::string::npos);
  session.apply(UndoOp{});
  EXPECT_EQ(session.scene(), [] {
    EditSession s(two_pairs());
    s.apply(cage_of({10, 11}));
    s.apply(cage_of({20, 21}));
    return s.scene();
  }());
  // The whole script runs, and replaying its history gives the same scene.
  EditSession run(two_pairs());
  for (const auto& o : ops) run.apply(o.op);
  EditSession replay(two_pairs());
  for (const EditOp& o : run.history()) replay.apply(o);
  EXPECT_EQ(replay.scene(), run.scene());
  EXPECT_EQ(scene_to_json(replay.scene()), scene_to_json(run.scene()));
}

TEST(ClipOps, UntieRemovesOnlyTheTiesThatCrossTheCage) {
  EditSession session(two_pairs());
  session.apply(cage_of({10, 11}));
  EXPECT_EQ(session.apply(UntieOp{0}).interactions_removed, 0);  // both partners inside
  session.apply(cage_of({20}));
  const OpReport r = session.apply(UntieOp{1});
  EXPECT_EQ(r.interactions_removed, 18);  // 20's nine spatial and nine temporal ties to 21
  EXPECT_EQ(session.scene().spatial.size(), 9u);
  EXPECT_EQ(session.scene().temporal.size(), 9u);
  for (const SpatialInteraction& it : session.scene().spatial) EXPECT_EQ(it.a + it.b, 1);  // the first pair's
  session.apply(UndoOp{});
  EXPECT_EQ(session.scene().spatial.size(), 18u);
}

// The undo stack keeps no more whole scenes than its memory budget allows,
// but always one step to undo.
TEST(ClipOps, TheUndoStackStaysWithinItsMemoryBudget) {
  SessionOptions so;
  so.history_bytes = 1;  // less than one scene: one step back only
  EditSession session(two_pairs(), so);
  session.apply(cage_of({10, 11}));
  session.apply(CopyOp{0, {}});
  session.apply(PasteOp{});
  session.apply(PasteOp{});
  EXPECT_EQ(session.scene().characters.size(), 8u);
  session.apply(UndoOp{});
  EXPECT_EQ(session.scene().characters.size(), 6u);
  EXPECT_NE(error_of(session, UndoOp{}).find("nothing to undo"), std::string::npos);
  EditSession roomy(two_pairs());  // the default budget keeps them all
  roomy.apply(cage_of({10, 11}));
  roomy.apply(CopyOp{0, {}});
  roomy.apply(PasteOp{});
  roomy.apply(PasteOp{});
  for (int k = 0; k < 3; ++k) roomy.apply(UndoOp{});
  EXPECT_EQ(roomy.scene(), two_pairs());
}
