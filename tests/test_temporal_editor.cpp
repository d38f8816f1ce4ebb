// The temporal cage editor (crowd/temporal_editor.h, thesis eq. 4.10–4.11):
// no drag leaves the tracks as they are, a common shift of every cage
// vertex shifts the enclosed times by as much (ratios 1), synchronisations
// (eq. 4.2) hold after a drag, an absurd drag keeps every boundary time
// ratio within [0.3, 3] and every track strictly increasing (during the drag
// and after the snapback), bad input is refused with the editor unchanged.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "base/error.h"
#include "crowd/cage.h"
#include "crowd/cage_binding.h"
#include "crowd/scene.h"
#include "crowd/temporal_editor.h"

namespace troupe::crowd {
namespace {

// Characters of 301 points (10 s at 30 fps) walking along x, one per row.
Scene tracks(int count) {
  Scene s;
  s.fps = 30;
  for (int c = 0; c < count; ++c) {
    Character ch;
    ch.id = 10 + c;
    for (int k = 0; k <= 300; ++k) {
      ch.path.push_back({1.3 * k / 30.0, 2.0 * c});
      ch.time.push_back(k / 30.0);
    }
    s.characters.push_back(ch);
  }
  return s;
}

// A counter-clockwise rectangle in the time-track plane with `per_side`
// edges along time on the bottom and top and two on each side.
CageShape time_rect(double t0, double t1, double r0, double r1, int per_side) {
  CageShape c;
  c.domain = CageDomain::time;
  for (int k = 0; k < per_side; ++k) c.boundary.push_back({t0 + (t1 - t0) * k / per_side, r0});
  c.boundary.push_back({t1, r0});
  c.boundary.push_back({t1, 0.5 * (r0 + r1)});
  for (int k = 0; k < per_side; ++k) c.boundary.push_back({t1 - (t1 - t0) * k / per_side, r1});
  c.boundary.push_back({t0, r1});
  c.boundary.push_back({t0, 0.5 * (r0 + r1)});
  return c;
}

struct Fixture {
  Scene scene;
  CageShape shape;
  CageMesh mesh;
  CageBinding binding;
  Fixture(Scene s, CageShape c, double padding)
      : scene(std::move(s)),
        shape(std::move(c)),
        mesh(triangulate_cage(shape.boundary)),
        binding(bind_cage(scene, shape, BindOptions{padding})) {}
  int m() const { return binding.boundary_count(); }
  // Applies the editor's result to a copy of the scene (throws if a track
  // would stop increasing).
  Scene applied(const TemporalEditor& ed) const {
    Scene out = scene;
    apply_cage_displacements(binding, ed.displacements(), out);
    return out;
  }
};

TemporalHandle vertex_handle(int v, double t) {
  TemporalHandle h;
  h.kind = TemporalHandle::Kind::cage_vertex;
  h.vertex = v;
  h.target = t;
  return h;
}

TemporalHandle point_handle(PointRef p, double t) {
  TemporalHandle h;
  h.kind = TemporalHandle::Kind::track_point;
  h.point = p;
  h.target = t;
  return h;
}

std::vector<double> targets_of(const std::vector<TemporalHandle>& hs) {
  std::vector<double> t;
  for (const TemporalHandle& h : hs) t.push_back(h.target);
  return t;
}

// Smallest time step over every track of the scene, seconds.
double min_step(const Scene& s) {
  double m = std::numeric_limits<double>::infinity();
  for (const Character& c : s.characters)
    for (std::size_t k = 0; k + 1 < c.time.size(); ++k) m = std::min(m, c.time[k + 1] - c.time[k]);
  return m;
}

TEST(TemporalEditor, NoDragLeavesTheTracksUnchanged) {
  Fixture f(tracks(2), time_rect(2, 8, -0.4, 1.4, 4), 0.5);
  const std::vector<TemporalHandle> hs{vertex_handle(0, f.binding.rest[0].x), vertex_handle(3, f.binding.rest[3].x),
                                       point_handle({1, 150}, 5.0)};
  TemporalEditor ed;
  ed.begin(f.scene, f.mesh, f.binding, hs);
  const TemporalSolveStats st = ed.solve(targets_of(hs));
  for (int i = 0; i < f.m(); ++i) EXPECT_NEAR(ed.times()[i], f.binding.rest[i].x, 1e-9) << i;
  const Scene out = f.applied(ed);
  for (std::size_t c = 0; c < out.characters.size(); ++c)
    for (std::size_t k = 0; k < out.characters[c].time.size(); ++k)
      ASSERT_NEAR(out.characters[c].time[k], f.scene.characters[c].time[k], 1e-9) << c << " " << k;
  EXPECT_LT(st.handle_residual_s, 1e-9);
  EXPECT_NEAR(st.min_ratio, 1, 1e-9);
  EXPECT_NEAR(st.max_ratio, 1, 1e-9);
  EXPECT_NEAR(st.energy, 0, 1e-15);
  EXPECT_EQ(st.active_constraints, 0);
  // Bottom and top edges along time are bounded, the vertical sides are not.
  EXPECT_EQ(st.ratio_rows, 2 * 8);
}

TEST(TemporalEditor, CommonShiftMovesEnclosedTimesByAsMuch) {
  Fixture f(tracks(2), time_rect(2, 8, -0.4, 1.4, 4), 0.5);
  const double dt = 0.25;
  std::vector<TemporalHandle> hs;
  for (int i = 0; i < f.m(); ++i) hs.push_back(vertex_handle(i, f.binding.rest[i].x + dt));
  TemporalEditor ed;
  ed.begin(f.scene, f.mesh, f.binding, hs);
  const TemporalSolveStats st = ed.solve(targets_of(hs));
  EXPECT_LT(st.handle_residual_s, 1e-9);
  EXPECT_NEAR(st.min_ratio, 1, 1e-9);
  EXPECT_NEAR(st.max_ratio, 1, 1e-9);
  EXPECT_EQ(st.active_constraints, 0);
  const Scene out = f.applied(ed);
  int full = 0;
  for (int r = 0; r < f.binding.enclosed(); ++r) {
    const PointRef p = f.binding.points[r];
    const double moved = out.characters[p.character].time[p.index] - f.scene.characters[p.character].time[p.index];
    // γ·Δt, exactly Δt inside the padding (float weights: 1e-6 s).
    EXPECT_NEAR(moved, f.binding.gamma[r] * dt, 1e-6) << p.character << " " << p.index;
    if (f.binding.gamma[r] == 1) ++full;
  }
  EXPECT_GT(full, 200);
  EXPECT_GT(min_step(out), 0);
  ed.release();
}

TEST(TemporalEditor, WholeTrackCageShiftsEveryTime) {
  Fixture f(tracks(2), time_rect(-1, 11, -0.4, 1.4, 3), 0);
  std::vector<TemporalHandle> hs;
  for (int i = 0; i < f.m(); ++i) hs.push_back(vertex_handle(i, f.binding.rest[i].x - 2));
  TemporalEditor ed;
  ed.begin(f.scene, f.mesh, f.binding, hs);
  ed.solve(targets_of(hs));
  ASSERT_EQ(f.binding.enclosed(), 602);
  const Scene out = f.applied(ed);
  for (std::size_t c = 0; c < 2; ++c)
    for (std::size_t k = 0; k < out.characters[c].time.size(); ++k)
      ASSERT_NEAR(out.characters[c].time[k], f.scene.characters[c].time[k] - 2, 1e-5);
}

TEST(TemporalEditor, DragKeepsSynchronisation) {
  // A at 5 s meets B at 4 s (g = 1). Pin the cage's start, drag the end
  // of A's row later: without the synchronisation the two would drift.
  // (Default padding: half of each track blends in, so the cage's end can
  // move this far without folding the tracks.)
  Scene s = tracks(2);
  s.temporal.push_back({0, 150, 1, 120, 1.0});
  const auto drag = [](const Scene& scene, double* drift, const TemporalOptions& opt = {}) {
    Fixture f(scene, time_rect(2, 8, -0.4, 1.4, 4), -1);
    std::vector<TemporalHandle> hs;
    for (int i = 0; i < f.m(); ++i)
      if (f.binding.rest[i].x == 2) hs.push_back(vertex_handle(i, 2));
    hs.push_back(vertex_handle(4, 9.5));  // (8, −0.4): the bottom right corner
    EXPECT_EQ(f.binding.rest[4].x, 8);
    EXPECT_EQ(f.binding.rest[4].y, -0.4);
    TemporalEditor ed;
    ed.begin(scene, f.mesh, f.binding, hs, opt);
    const TemporalSolveStats st = ed.solve(targets_of(hs));
    const Scene out = f.applied(ed);
    const double ta = out.characters[0].time[150], tb = out.characters[1].time[120];
    EXPECT_GT(ta - 5, 0.1);  // the drag moved A's meeting point
    *drift = std::abs(ta - tb - 1.0);
    return st;
  };
  double drift = 0;
  const TemporalSolveStats st = drag(s, &drift);
  EXPECT_EQ(st.interactions, 1);
  EXPECT_TRUE(st.exact_sync);
  EXPECT_LE(st.sync_residual_s, 1e-3);
  EXPECT_LE(drift, 1e-3);
  EXPECT_NEAR(drift, st.sync_residual_s, 1e-5);
  Scene free = s;
  free.temporal.clear();
  double free_drift = 0;
  drag(free, &free_drift);
  EXPECT_GT(free_drift, 0.05);
  // Only the soft E_M′ (the thesis's form): much closer than free, not exact.
  TemporalOptions soft;
  soft.exact_sync = false;
  double soft_drift = 0;
  const TemporalSolveStats ss = drag(s, &soft_drift, soft);
  EXPECT_FALSE(ss.exact_sync);
  EXPECT_LT(soft_drift, 0.2 * free_drift);
  EXPECT_GT(soft_drift, drift);
}

TEST(TemporalEditor, ContradictorySynchronisationsFallBackToTheSoftTerm) {
  // A at 5 s cannot be both at B's 5 s and 1 s after it: the equalities
  // contradict, the drag still solves, E_M′ splits the difference.
  Scene s = tracks(2);
  s.temporal.push_back({0, 150, 1, 150, 0.0});
  s.temporal.push_back({0, 150, 1, 150, 1.0});
  Fixture f(s, time_rect(2, 8, -0.4, 1.4, 4), -1);
  const std::vector<TemporalHandle> hs{vertex_handle(0, 2), vertex_handle(4, 8.5)};
  TemporalEditor ed;
  ed.begin(f.scene, f.mesh, f.binding, hs);
  const TemporalSolveStats st = ed.solve(targets_of(hs));
  EXPECT_FALSE(st.exact_sync);
  EXPECT_EQ(st.interactions, 2);
  EXPECT_NEAR(st.sync_residual_s, 0.5, 0.05);
  EXPECT_GT(min_step(f.applied(ed)), 0);
}

TEST(TemporalEditor, PartnerOutsideTheCageIsKept) {
  // B's point is outside the cage (row 1 is not enclosed): A's must stay at
  // B's time + g whatever the drag.
  Scene s = tracks(2);
  s.temporal.push_back({0, 150, 1, 150, 0.0});
  Fixture f(s, time_rect(2, 8, -0.4, 0.45, 4), 0.5);
  std::vector<TemporalHandle> hs{vertex_handle(0, 2), vertex_handle(4, 9)};
  TemporalEditor ed;
  ed.begin(f.scene, f.mesh, f.binding, hs);
  const TemporalSolveStats st = ed.solve(targets_of(hs));
  const Scene out = f.applied(ed);
  EXPECT_EQ(st.interactions, 1);
  EXPECT_LE(std::abs(out.characters[0].time[150] - 5.0), 1e-3);
  EXPECT_LE(st.sync_residual_s, 1e-3);
}

TEST(TemporalEditor, AbsurdDragKeepsTimeMonotone) {
  Fixture f(tracks(3), time_rect(2, 8, -0.4, 2.4, 4), 0.5);
  // Pin vertex 2 (t = 5, bottom) and drag its left neighbour 1 (t = 3.5)
  // 20 s past it; and a track point of the top row 30 s back.
  std::vector<TemporalHandle> hs{vertex_handle(2, 5), vertex_handle(1, 25), point_handle({2, 200}, -20)};
  TemporalEditor ed;
  ed.begin(f.scene, f.mesh, f.binding, hs);
  const TemporalSolveStats st = ed.solve(targets_of(hs));
  EXPECT_GT(st.active_constraints, 0);
  EXPECT_GE(st.min_ratio, 0.3 - 1e-3);
  EXPECT_LE(st.max_ratio, 3 + 1e-3);
  EXPECT_GT(st.min_track_ratio, 0);
  const Scene during = f.applied(ed);
  EXPECT_GT(min_step(during), 0);
  EXPECT_NO_THROW(validate(during));
  // The edit happened: the handle pulled as far as the bounds allow.
  EXPECT_GT(ed.times()[1] - 3.5, 0.5);

  const TemporalSnapbackStats sb = ed.release();
  EXPECT_TRUE(sb.needed);
  EXPECT_GT(sb.active_before, 0);
  EXPECT_GE(sb.after.min_ratio, 0.3 - 1e-3);
  EXPECT_LE(sb.after.max_ratio, 3 + 1e-3);
  const Scene after = f.applied(ed);
  EXPECT_GT(min_step(after), 0);
  EXPECT_NO_THROW(validate(after));
  // Snapback relaxes towards the rest shape (lower handle weight).
  EXPECT_LE(sb.after.energy, st.energy + 1e-12);
  EXPECT_FALSE(ed.active());
}

TEST(TemporalEditor, TrackRowsKeepTracksIncreasingWithoutPadding) {
  // No padding: the points just inside the cage's end move with it, the
  // ones just outside stay, so a shift later than one frame would fold the
  // tracks unless the track-step rows hold them.
  Fixture f(tracks(2), time_rect(2, 8, -0.4, 1.4, 4), 0);
  std::vector<TemporalHandle> hs;
  for (int i = 0; i < f.m(); ++i) hs.push_back(vertex_handle(i, f.binding.rest[i].x + 1.0));
  TemporalEditor ed;
  ed.begin(f.scene, f.mesh, f.binding, hs);
  const TemporalSolveStats st = ed.solve(targets_of(hs));
  EXPECT_GT(st.track_rows, 0);
  EXPECT_GE(st.min_track_ratio, 0.1 - 1e-6);
  const Scene out = f.applied(ed);
  EXPECT_GE(min_step(out), 0.1 / 30 - 1e-6);
  EXPECT_NO_THROW(validate(out));
}

TEST(TemporalEditor, RefusesBadInputAndStaysUnchanged) {
  Fixture f(tracks(2), time_rect(2, 8, -0.4, 0.45, 4), 0.5);  // encloses row 0 only
  TemporalEditor ed;
  const auto message = [&](const std::vector<TemporalHandle>& hs, const CageBinding& b) {
    try {
      ed.begin(f.scene, f.mesh, b, hs);
    } catch (const troupe::base::Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message({vertex_handle(0, std::nan(""))}, f.binding).find("non-finite target"), std::string::npos);
  EXPECT_NE(message({point_handle({1, 100}, 3)}, f.binding).find("does not enclose"), std::string::npos);
  EXPECT_NE(message({vertex_handle(99, 3)}, f.binding).find("cage vertex 99"), std::string::npos);
  EXPECT_NE(message({}, f.binding).find("no handle"), std::string::npos);
  CageShape space;
  space.boundary = {{-1, -1}, {20, -1}, {20, 1}, {-1, 1}};
  const CageBinding sb = bind_cage(f.scene, space);
  EXPECT_NE(message({vertex_handle(0, 3)}, sb).find("space cage"), std::string::npos);
  EXPECT_FALSE(ed.active());
  EXPECT_THROW(ed.solve({1.0}), troupe::base::Error);

  TemporalOptions bad;
  bad.ratio_min = 2;
  EXPECT_THROW(ed.begin(f.scene, f.mesh, f.binding, {vertex_handle(0, 2)}, bad), troupe::base::Error);
  EXPECT_FALSE(ed.active());

  const std::vector<TemporalHandle> hs{vertex_handle(0, 2), vertex_handle(4, 8.5)};
  ed.begin(f.scene, f.mesh, f.binding, hs);
  ed.solve(targets_of(hs));
  const std::vector<double> before = ed.times();
  EXPECT_THROW(ed.solve({2, std::nan("")}), troupe::base::Error);
  EXPECT_THROW(ed.solve({2}), troupe::base::Error);
  EXPECT_EQ(ed.times(), before);
  // A failed begin keeps the drag in progress.
  EXPECT_THROW(ed.begin(f.scene, f.mesh, f.binding, {vertex_handle(0, std::nan(""))}), troupe::base::Error);
  EXPECT_TRUE(ed.active());
  EXPECT_EQ(ed.times(), before);
}

}  // namespace
}  // namespace troupe::crowd
