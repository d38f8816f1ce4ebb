// The spatial cage editor (eq. 4.5–4.7) and snapback (eq. 4.8): the
// invariants of the crowd engine, on small hand-built scenes.
#include <gtest/gtest.h>

#include <cmath>

#include "crowd/cage.h"
#include "crowd/cage_binding.h"
#include "crowd/polygon.h"
#include "crowd/spatial_editor.h"

using namespace troupe::crowd;

namespace {

SpatialInteraction interaction(const Scene& s, int a, int i, int b, int j) {
  SpatialInteraction it;
  EXPECT_TRUE(exact_spatial_interaction(s, a, i, b, j, it));
  return it;
}

// Three characters walking along +x side by side, 1 m apart, 60 frames at
// 0.1 m per frame, the first two interacting every 10 frames.
Scene walkers() {
  Scene s;
  for (int c = 0; c < 3; ++c) {
    Character ch;
    ch.id = c + 1;
    for (int k = 0; k < 60; ++k) {
      ch.path.push_back({0.1 * k, c * 1.0 + 0.05 * std::sin(0.2 * k + c)});
      ch.time.push_back(k / 30.0);
    }
    s.characters.push_back(ch);
  }
  for (int k = 0; k < 60; k += 10) s.spatial.push_back(interaction(s, 0, k, 1, k));
  validate(s);
  return s;
}

// An 8 m × 4 m box cage with 16 boundary vertices (corners at 0, 4, 8, 12).
std::vector<Vec2> box16() {
  const Vec2 c[4] = {{-1, -1}, {7, -1}, {7, 3}, {-1, 3}};
  std::vector<Vec2> b;
  for (int e = 0; e < 4; ++e)
    for (int q = 0; q < 4; ++q) b.push_back(c[e] + (q / 4.0) * (c[(e + 1) % 4] - c[e]));
  return b;
}
const std::vector<Vec2> kBox = box16();

struct Fixture {
  Scene scene = walkers();
  CageShape shape{CageDomain::space, kBox};
  CageMesh mesh = triangulate_cage(kBox);
  CageBinding binding;
  explicit Fixture(double padding = 0) { binding = bind_cage(scene, shape, {padding}); }
  std::vector<Vec2> displacements(const SpatialEditor& ed) const {
    std::vector<Vec2> d(binding.points.size());
    const auto v = ed.deformed_boundary();
    const CageDeformJob job{&binding, v, d, 0, {}};
    EXPECT_TRUE(job.Run());
    return d;
  }
};

std::vector<SpatialHandle> all_vertices(const std::vector<Vec2>& targets) {
  std::vector<SpatialHandle> h;
  for (int i = 0; i < static_cast<int>(targets.size()); ++i)
    h.push_back({SpatialHandle::Kind::cage_vertex, i, {}, targets[i]});
  return h;
}

}  // namespace

TEST(SpatialEditor, BindingEnclosesEveryPointOfTheBox) {
  Fixture s;
  EXPECT_EQ(s.binding.enclosed(), 180);
  for (double g : s.binding.gamma) EXPECT_EQ(g, 1.0);
}

TEST(SpatialEditor, NoDragLeavesPathsUnchanged) {
  Fixture s;
  SpatialEditor ed;
  ed.begin(s.scene, s.mesh, s.binding, {{SpatialHandle::Kind::cage_vertex, 0, {}, kBox[0]}});
  const auto st = ed.solve({kBox[0]});
  EXPECT_LT(st.energy_arap, 1e-16);
  const auto d = s.displacements(ed);
  for (const Vec2& v : d) EXPECT_LT(norm(v), 1e-9);
  Scene out = s.scene;
  apply_cage_displacements(s.binding, d, out);
  for (std::size_t c = 0; c < out.characters.size(); ++c)
    for (std::size_t k = 0; k < out.characters[c].path.size(); ++k)
      EXPECT_LT(norm(out.characters[c].path[k] - s.scene.characters[c].path[k]), 1e-9);
}

TEST(SpatialEditor, TranslatingAllCageVerticesMovesPathsRigidlyWithZeroEnergy) {
  Fixture s;
  std::vector<Vec2> target;
  for (const Vec2& v : kBox) target.push_back(v + Vec2{3, -2});
  SpatialEditor ed;
  ed.begin(s.scene, s.mesh, s.binding, all_vertices(target));
  const auto st = ed.solve(target);
  EXPECT_LT(st.energy_arap, 1e-8);
  EXPECT_LT(st.interaction_residual_m, 1e-6);
  for (const Vec2& d : s.displacements(ed)) {
    EXPECT_NEAR(d.x, 3, 1e-5);
    EXPECT_NEAR(d.y, -2, 1e-5);
  }
  for (std::size_t i = 0; i < ed.deformed().size(); ++i)
    EXPECT_LT(norm(ed.deformed()[i] - (s.mesh.vertices[i] + Vec2{3, -2})), 1e-6);
}

TEST(SpatialEditor, RotatingAllCageVerticesRotatesPathsRigidlyWithZeroEnergy) {
  Fixture s;
  const double a = 30 * M_PI / 180, cs = std::cos(a), sn = std::sin(a);
  const auto rotate = [&](Vec2 p) { return Vec2{cs * p.x - sn * p.y + 1, sn * p.x + cs * p.y - 2}; };
  std::vector<Vec2> target;
  for (const Vec2& v : kBox) target.push_back(rotate(v));
  SpatialEditor ed;
  ed.begin(s.scene, s.mesh, s.binding, all_vertices(target));
  const auto st = ed.solve(target);
  EXPECT_LT(st.energy_arap, 1e-8);
  const auto d = s.displacements(ed);
  for (std::size_t r = 0; r < d.size(); ++r) {
    const Vec2 want = rotate(s.binding.base[r]);
    EXPECT_LT(norm(s.binding.base[r] + d[r] - want), 1e-5);
  }
  Scene out = s.scene;
  apply_cage_displacements(s.binding, d, out);
  EXPECT_LT(max_spatial_residual(out), 1e-4);  // eq. 4.1 is rotation invariant
}

TEST(SpatialEditor, DraggingOneCornerKeepsInteractionsWithinOneCentimetre) {
  Fixture s;
  SpatialEditor ed;
  ed.begin(s.scene, s.mesh, s.binding,
           {{SpatialHandle::Kind::cage_vertex, 0, {}, kBox[0]}, {SpatialHandle::Kind::cage_vertex, 8, {}, kBox[8]}});
  SpatialSolveStats st;
  // A 1.8 m drag of the far corner of an 8 m × 4 m cage, in 10 mouse moves.
  for (int step = 1; step <= 10; ++step) st = ed.solve({kBox[0], kBox[8] + (0.1 * step) * Vec2{1, 1.5}});
  EXPECT_EQ(st.interactions, 6);
  EXPECT_LT(st.interaction_residual_m, 0.01);
  EXPECT_LT(st.handle_residual_m, 0.05);
  EXPECT_GT(st.energy_arap, 1e-6);  // it did deform
  Scene out = s.scene;
  apply_cage_displacements(s.binding, s.displacements(ed), out);
  EXPECT_LT(max_spatial_residual(out), 0.01);
  // The far corner moved, the pinned one did not.
  EXPECT_GT(norm(out.characters[2].path[59] - s.scene.characters[2].path[59]), 0.3);
  EXPECT_LT(norm(ed.deformed_boundary()[0] - kBox[0]), 0.05);
}

TEST(SpatialEditor, DraggingAnEnclosedPathPointMovesIt) {
  Fixture s;
  SpatialEditor ed;
  const PointRef p{2, 30};
  const Vec2 start = s.scene.characters[2].path[30];
  ed.begin(s.scene, s.mesh, s.binding,
           {{SpatialHandle::Kind::path_point, -1, p, start}, {SpatialHandle::Kind::cage_vertex, 0, {}, kBox[0]}});
  SpatialSolveStats st;
  for (int step = 1; step <= 10; ++step) st = ed.solve({start + Vec2{0, 0.05 * step}, kBox[0]});
  const auto d = s.displacements(ed);
  const Vec2 moved = s.binding.base[s.binding.row(p)] + d[s.binding.row(p)];
  EXPECT_LT(norm(moved - (start + Vec2{0, 0.5})), 0.05);
  // A point drag stretches the cage locally, against the interactions
  // next to it: the residual stays within a centimetre and a half.
  EXPECT_LT(st.interaction_residual_m, 0.015);
}

TEST(SpatialEditor, PartnerOutsideTheCageFixesThePointAndItsNeighbours) {
  Scene scene = walkers();
  // A cage around characters 0 only (y ≈ 0): its interactions with 1 cross the boundary.
  std::vector<Vec2> low;
  for (int q = 0; q <= 8; ++q) low.push_back({-1.0 + q, -0.5});
  for (int q = 8; q >= 0; --q) low.push_back({-1.0 + q, 0.5});
  const CageBinding b = bind_cage(scene, {CageDomain::space, low}, {0});
  const CageMesh mesh = triangulate_cage(low);
  SpatialEditor ed;
  ed.begin(scene, mesh, b, {{SpatialHandle::Kind::cage_vertex, 4, {}, low[4]}});
  const auto st = ed.solve({low[4] + Vec2{0, -1.0}});
  EXPECT_EQ(st.interactions, 0);
  EXPECT_EQ(st.fixed_points, 6 * 3 - 1);  // 6 interactions × (point + 2 neighbours), point 0 has one neighbour
  std::vector<Vec2> d(b.points.size());
  const auto v = ed.deformed_boundary();
  EXPECT_TRUE((CageDeformJob{&b, v, d, 1, {}}.Run()));
  for (int k : {10, 20, 30}) EXPECT_LT(norm(d[b.row({0, k})]), 0.01) << k;
}

TEST(SpatialEditor, SnapbackBringsEveryEdgeRatioWithinBounds) {
  Fixture s;
  SpatialEditor ed;
  ed.begin(s.scene, s.mesh, s.binding,
           {{SpatialHandle::Kind::cage_vertex, 0, {}, kBox[0]}, {SpatialHandle::Kind::cage_vertex, 8, {}, kBox[8]}});
  ed.solve({kBox[0], kBox[8] + Vec2{25, 20}});  // far beyond 2× stretch
  const auto before = edge_ratios(s.mesh, ed.deformed());
  EXPECT_GT(*std::max_element(before.begin(), before.end()), 2.0);
  const SnapbackStats st = ed.release();
  EXPECT_TRUE(st.needed);
  EXPECT_GT(st.violated_edges, 0);
  const auto after = edge_ratios(s.mesh, ed.deformed());
  for (double r : after) {
    EXPECT_GE(r, 0.5 - 1e-3);
    EXPECT_LE(r, 2.0 + 1e-3);
  }
  EXPECT_FALSE(ed.active());
}

TEST(SpatialEditor, ReleaseWithinBoundsChangesNothing) {
  Fixture s;
  SpatialEditor ed;
  ed.begin(s.scene, s.mesh, s.binding, {{SpatialHandle::Kind::cage_vertex, 4, {}, kBox[4]}});
  ed.solve({kBox[4] + Vec2{0.3, 0.2}});
  const auto before = ed.deformed();
  const SnapbackStats st = ed.release();
  EXPECT_FALSE(st.needed);
  EXPECT_EQ(ed.deformed(), before);
}

TEST(SpatialEditor, RejectsBadHandlesAndTargetsLeavingTheStateUnchanged) {
  Fixture s;
  SpatialEditor ed;
  EXPECT_THROW(ed.begin(s.scene, s.mesh, s.binding, {}), troupe::base::Error);
  EXPECT_THROW(ed.begin(s.scene, s.mesh, s.binding, {{SpatialHandle::Kind::cage_vertex, 16, {}, {0, 0}}}),
               troupe::base::Error);
  EXPECT_THROW(ed.begin(s.scene, s.mesh, s.binding, {{SpatialHandle::Kind::cage_vertex, 0, {}, {NAN, 0}}}),
               troupe::base::Error);
  EXPECT_THROW(ed.begin(s.scene, s.mesh, s.binding, {{SpatialHandle::Kind::path_point, -1, {5, 0}, {0, 0}}}),
               troupe::base::Error);
  EXPECT_FALSE(ed.active());
  ed.begin(s.scene, s.mesh, s.binding, {{SpatialHandle::Kind::cage_vertex, 0, {}, kBox[0]}});
  ed.solve({kBox[0] + Vec2{0.5, 0}});
  const auto before = ed.deformed();
  EXPECT_THROW(ed.solve({{INFINITY, 0}}), troupe::base::Error);
  EXPECT_THROW(ed.solve({kBox[0], kBox[4]}), troupe::base::Error);
  EXPECT_EQ(ed.deformed(), before);
}
