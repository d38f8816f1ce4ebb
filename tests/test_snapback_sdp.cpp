// Snapback (eq. 4.8) against the SDP relaxation the thesis solved instead
// (eq. 4.9, Shor's relaxation, solved here with CSDP).
//
// The snapback QCQP  min xᵀS0x + s0ᵀx + c0  s.t.  lo_e ≤ ‖x_j − x_i‖² ≤ hi_e
// is relaxed by replacing xxᵀ with a matrix X and asking only
//   Y = [[X, x], [xᵀ, 1]] ⪰ 0,   lo_e ≤ Tr(E_e X) ≤ hi_e,
// minimising Tr(S0 X) + s0ᵀx + c0. Every feasible x gives the feasible
// Y = [x; 1][x; 1]ᵀ with the same objective, so the relaxation's optimum is
// a lower bound on every feasible snapback result. On small cages (4–8
// boundary vertices, no interior vertices) dragged until edges leave
// [0.5, 2], the test checks that our result is feasible, not below the
// bound, and within a measured relative gap of it, and prints the gaps.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "crowd/cage.h"
#include "crowd/cage_binding.h"
#include "crowd/polygon.h"
#include "crowd/snapback.h"
#include "crowd/spatial_editor.h"

#include <csdp/declarations.h>

namespace troupe::crowd {
namespace {

// CSDP's problem in its own form: max Tr(C Z) s.t. Tr(A_k Z) = a_k, Z ⪰ 0,
// Z = diag(Y (#n+1 square), slacks (#2E diagonal)). CSDP indexes from 1 and
// frees everything with free(), so everything is malloc'd.
struct CsdpProblem {
  int dim = 0;  // Σ block sizes
  int k = 0;    // constraints
  blockmatrix C{};
  double* a = nullptr;
  constraintmatrix* constraints = nullptr;
};

template <class T>
T* alloc(std::size_t count) {
  auto* p = static_cast<T*>(std::calloc(count, sizeof(T)));
  if (p == nullptr) std::abort();
  return p;
}

// A constraint block with `entries` (i, j, value) (i ≤ j, 1-based; an
// off-diagonal value stands for both (i, j) and (j, i)).
struct Entry {
  int i, j;
  double v;
};
sparseblock* make_block(int block, int size, int constraint, const std::vector<Entry>& entries) {
  auto* b = alloc<sparseblock>(1);
  b->blocknum = block;
  b->blocksize = size;
  b->constraintnum = constraint;
  b->numentries = static_cast<int>(entries.size());
  b->entries = alloc<double>(entries.size() + 1);
  b->iindices = alloc<int>(entries.size() + 1);
  b->jindices = alloc<int>(entries.size() + 1);
  for (std::size_t q = 0; q < entries.size(); ++q) {
    b->iindices[q + 1] = std::min(entries[q].i, entries[q].j);
    b->jindices[q + 1] = std::max(entries[q].i, entries[q].j);
    b->entries[q + 1] = entries[q].v;
  }
  return b;
}

// Shor's relaxation of the snapback problem (without the constant c0).
CsdpProblem shor_relaxation(const SnapbackProblem& p) {
  const int n = p.n, E = static_cast<int>(p.edges.size()), m = n + 1;
  CsdpProblem q;
  q.dim = m + 2 * E;
  q.k = 1 + 2 * E;
  q.C.nblocks = 2;
  q.C.blocks = alloc<blockrec>(3);
  q.C.blocks[1].blockcategory = MATRIX;
  q.C.blocks[1].blocksize = m;
  q.C.blocks[1].data.mat = alloc<double>(static_cast<std::size_t>(m) * m);
  double* c = q.C.blocks[1].data.mat;
  for (int i = 1; i <= n; ++i) {
    for (int j = 1; j <= n; ++j) c[ijtok(i, j, m)] = -p.S0[static_cast<std::size_t>(i - 1) * n + (j - 1)];
    c[ijtok(i, m, m)] = c[ijtok(m, i, m)] = -0.5 * p.s0[i - 1];
  }
  q.C.blocks[2].blockcategory = DIAG;
  q.C.blocks[2].blocksize = 2 * E;
  q.C.blocks[2].data.vec = alloc<double>(2 * static_cast<std::size_t>(E) + 1);

  q.a = alloc<double>(static_cast<std::size_t>(q.k) + 1);
  q.constraints = alloc<constraintmatrix>(static_cast<std::size_t>(q.k) + 1);
  // 1: the corner of Y is 1.
  q.a[1] = 1;
  q.constraints[1].blocks = make_block(1, m, 1, {{m, m, 1.0}});
  // Per edge: Tr(E_e X) − s = lo and Tr(E_e X) + s' = hi.
  for (int e = 0; e < E; ++e) {
    const int xi = 2 * p.edges[e][0] + 1, xj = 2 * p.edges[e][1] + 1;
    const std::vector<Entry> len2{{xi, xi, 1},         {xj, xj, 1},         {xi, xj, -1},
                                  {xi + 1, xi + 1, 1}, {xj + 1, xj + 1, 1}, {xi + 1, xj + 1, -1}};
    for (int side = 0; side < 2; ++side) {
      const int k = 2 + 2 * e + side;
      q.a[k] = side == 0 ? p.lo[e] : p.hi[e];
      sparseblock* y = make_block(1, m, k, len2);
      y->next = make_block(2, 2 * E, k, {{2 * e + 1 + side, 2 * e + 1 + side, side == 0 ? -1.0 : 1.0}});
      q.constraints[k].blocks = y;
    }
  }
  return q;
}

struct SdpBound {
  int status = -1;        // CSDP's return code (0 = solved)
  double lower = 0;       // c0 − dual objective: the lower bound
  double primal = 0;      // c0 − primal objective
  std::vector<double> x;  // the relaxation's x (#n)
};

// CSDP 6.2's easy_sdp takes its print level from a param.csdp file in the
// working directory (default: a line per iteration on stdout); stdout is
// pointed at /dev/null around the call instead.
SdpBound solve_relaxation(const SnapbackProblem& p) {
  CsdpProblem q = shor_relaxation(p);
  blockmatrix X{}, Z{};
  double* y = nullptr;
  double pobj = 0, dobj = 0;
  std::fflush(stdout);
  const int saved = ::dup(1);
  const int null = ::open("/dev/null", O_WRONLY);
  if (saved >= 0 && null >= 0) ::dup2(null, 1);
  if (null >= 0) ::close(null);
  initsoln(q.dim, q.k, q.C, q.a, q.constraints, &X, &y, &Z);
  SdpBound r;
  r.status = easy_sdp(q.dim, q.k, q.C, q.a, q.constraints, 0.0, &X, &y, &Z, &pobj, &dobj);
  std::fflush(stdout);
  if (saved >= 0) ::dup2(saved, 1), ::close(saved);
  const int m = p.n + 1;
  for (int i = 1; i <= p.n; ++i) r.x.push_back(X.blocks[1].data.mat[ijtok(i, m, m)]);
  r.lower = p.c0 - dobj;
  r.primal = p.c0 - pobj;
  free_prob(q.dim, q.k, q.C, q.a, q.constraints, X, y, Z);
  return r;
}

struct Case {
  const char* name;
  std::vector<Vec2> boundary;          // CCW, metres
  std::vector<SpatialHandle> handles;  // pinned and dragged boundary vertices
};

std::vector<Vec2> regular(int m, double radius) {
  std::vector<Vec2> v;
  for (int k = 0; k < m; ++k) {
    const double a = 2 * M_PI * k / m;
    v.push_back({radius * std::cos(a), radius * std::sin(a)});
  }
  return v;
}

SpatialHandle at(int vertex, Vec2 target) {
  SpatialHandle h;
  h.kind = SpatialHandle::Kind::cage_vertex;
  h.vertex = vertex;
  h.target = target;
  return h;
}

std::vector<Case> cases() {
  std::vector<Case> out;
  {  // Square, one corner dragged far out along the diagonal, the opposite pinned.
    Case c{"square, corner out 3x", {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}, {}};
    c.handles = {at(0, {-1, -1}), at(2, {5, 5})};
    out.push_back(c);
  }
  {  // Pentagon, one vertex pulled sideways.
    Case c{"pentagon, vertex sideways", regular(5, 1.5), {}};
    c.handles = {at(0, c.boundary[0] + Vec2{1, 7}), at(2, c.boundary[2]), at(3, c.boundary[3])};
    out.push_back(c);
  }
  {  // Hexagon flattened: its top edge pushed down onto the bottom one.
    Case c{"hexagon, flattened", regular(6, 2), {}};
    c.handles = {at(4, c.boundary[4]), at(5, c.boundary[5]), at(1, {1, -1.5}), at(2, {-1, -1.5})};
    out.push_back(c);
  }
  {  // A long rectangle stretched to 3x its length.
    Case c{"rectangle, stretched", {{0, 0}, {4, 0}, {4, 1}, {0, 1}}, {}};
    c.handles = {at(0, {0, 0}), at(3, {0, 1}), at(1, {12, 0}), at(2, {12, 1})};
    out.push_back(c);
  }
  {  // An octagon with two neighbouring vertices dragged apart and a third pinned.
    Case c{"octagon, pulled apart", regular(8, 1.5), {}};
    c.handles = {at(1, c.boundary[1] + Vec2{-3, 3}), at(3, c.boundary[3] + Vec2{3, 3}), at(6, c.boundary[6])};
    out.push_back(c);
  }
  {  // A concave L-shaped hexagon folded: its arm rotated and stretched.
    Case c{"L-shape, arm folded", {{0, 0}, {3, 0}, {3, 1}, {1, 1}, {1, 3}, {0, 3}}, {}};
    c.handles = {at(0, {0, 0}), at(1, {3, 0}), at(4, {-7, 1.5}), at(5, {-7, 0.5})};
    out.push_back(c);
  }
  return out;
}

// A scene with two paths crossing the cage's bounding box.
Scene scene_through(const std::vector<Vec2>& boundary) {
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (const Vec2& v : boundary)
    x0 = std::min(x0, v.x), x1 = std::max(x1, v.x), y0 = std::min(y0, v.y), y1 = std::max(y1, v.y);
  Scene s;
  for (int c = 0; c < 2; ++c) {
    Character ch;
    ch.id = c + 1;
    const double y = y0 + (y1 - y0) * (c == 0 ? 0.3 : 0.6);
    for (int k = 0; k <= 60; ++k) {
      ch.path.push_back({x0 - 1 + (x1 - x0 + 2) * k / 60.0, y});
      ch.time.push_back(k / 30.0);
    }
    s.characters.push_back(ch);
  }
  validate(s);
  return s;
}

struct Outcome {
  double ours = 0, bound = 0, gap = 0;
  double sdp_violation = 0, sdp_x_objective = 0, from_sdp = 0;
  double min_before = 0, max_before = 0, min_after = 0, max_after = 0;
};

Outcome run_case(const Case& c) {
  Outcome o;
  const Scene scene = scene_through(c.boundary);
  const CageMesh mesh = triangulate_cage(c.boundary, TriangulateOptions{-1});
  EXPECT_EQ(mesh.vertices.size(), c.boundary.size()) << c.name;
  for (std::size_t i = 0; i < c.boundary.size(); ++i) EXPECT_EQ(mesh.vertices[i], c.boundary[i]) << c.name;
  const CageBinding binding = bind_cage(scene, CageShape{CageDomain::space, c.boundary});
  SpatialEditor editor;
  editor.begin(scene, mesh, binding, c.handles);
  std::vector<Vec2> targets;
  for (const SpatialHandle& h : c.handles) targets.push_back(h.target);
  editor.solve(targets);

  const SnapbackProblem problem = editor.snapback_problem();
  const SnapbackStats st = editor.release();
  EXPECT_TRUE(st.needed) << c.name << ": the drag should push an edge out of [0.5, 2]";
  EXPECT_TRUE(st.min_ratio_before < 0.5 || st.max_ratio_before > 2) << c.name;
  o.min_before = st.min_ratio_before, o.max_before = st.max_ratio_before;

  // Our result: feasible, and its objective is the problem's at it.
  std::vector<double> x;
  for (const Vec2& v : editor.deformed()) x.push_back(v.x), x.push_back(v.y);
  const std::vector<double> ratios = edge_ratios(mesh, editor.deformed());
  o.min_after = *std::min_element(ratios.begin(), ratios.end());
  o.max_after = *std::max_element(ratios.begin(), ratios.end());
  for (double r : ratios) {
    EXPECT_GE(r, 0.5 - 1e-3) << c.name;
    EXPECT_LE(r, 2 + 1e-3) << c.name;
  }
  EXPECT_LE(problem.max_violation(x), 1e-3) << c.name;
  o.ours = problem.objective(x);
  EXPECT_NEAR(o.ours, st.objective, 1e-9 * std::max(1.0, std::abs(o.ours))) << c.name;

  const SdpBound sdp = solve_relaxation(problem);
  EXPECT_EQ(sdp.status, 0) << c.name << ": CSDP did not solve the relaxation";
  EXPECT_TRUE(std::isfinite(sdp.lower)) << c.name;
  // Primal and dual objectives agree at CSDP's accuracy.
  EXPECT_NEAR(sdp.lower, sdp.primal, 1e-5 * std::max(1.0, std::abs(sdp.lower))) << c.name;
  o.bound = sdp.lower;
  // The relaxation's own x: how far it is from feasible, and the snapback
  // solver started from it (a second local optimum to compare with).
  o.sdp_violation = problem.max_violation(sdp.x);
  o.sdp_x_objective = problem.objective(sdp.x);
  o.from_sdp = solve_snapback(problem, sdp.x).objective;
  o.gap = (o.ours - o.bound) / std::abs(o.bound);
  return o;
}

// Measured gaps (docs/crowd.md): ≤ 0.15% when cages are stretched, 3.6%
// on the flattened hexagon, where the lower length bounds (the non-convex
// part) are active. The relaxation is tight on all six cases (its x is
// feasible and attains the bound), so the gap is the solver's distance
// from the global optimum; 5% leaves room above the largest.
constexpr double kMaxRelativeGap = 0.05;

TEST(SnapbackSdp, ObjectiveWithinTheGapOfTheRelaxationBound) {
  std::printf("%-26s %7s %7s %11s %11s %8s %9s %11s %11s\n", "case", "ratio<", "ratio>", "snapback", "SDP bound", "gap",
              "SDP x viol", "f(SDP x)", "from SDP x");
  for (const Case& c : cases()) {
    const Outcome o = run_case(c);
    std::printf("%-26s %7.3f %7.3f %11.6g %11.6g %7.3f%% %9.2g %11.6g %11.6g\n", c.name, o.min_before, o.max_before,
                o.ours, o.bound, 100 * o.gap, o.sdp_violation, o.sdp_x_objective, o.from_sdp);
    // The bound is a lower bound (sanity), and ours is close to it.
    EXPECT_LE(o.bound, o.ours + 1e-6 * std::abs(o.ours)) << c.name;
    EXPECT_LT(o.gap, kMaxRelativeGap) << c.name;
  }
  std::fflush(stdout);
}

// The relaxation itself on a problem whose answer is known: one edge of
// rest length 1 whose ends are pulled to 3 m apart (x0 = 0, x1 = 3 on a
// line) with lengths allowed in [0.5, 2]: the optimum puts them 2 m apart
// symmetrically, objective 2·0.5² = 0.5, and the relaxation is exact.
TEST(SnapbackSdp, RelaxationOfOneEdgeIsExact) {
  SnapbackProblem p;
  p.n = 4;
  p.S0.assign(16, 0.0);
  for (int i = 0; i < 4; ++i) p.S0[i * 4 + i] = 1;
  // ‖v0 − (0,0)‖² + ‖v1 − (3,0)‖² = xᵀx − 2·(0,0,3,0)·x + 9
  p.s0 = {0, 0, -6, 0};
  p.c0 = 9;
  p.edges = {{0, 1}};
  p.lo = {0.25};
  p.hi = {4};
  const SdpBound sdp = solve_relaxation(p);
  ASSERT_EQ(sdp.status, 0);
  EXPECT_NEAR(sdp.lower, 0.5, 1e-6);
  ASSERT_EQ(sdp.x.size(), 4u);
  EXPECT_NEAR(sdp.x[0], 0.5, 1e-4);
  EXPECT_NEAR(sdp.x[2], 2.5, 1e-4);
  const SnapbackSolution ours = solve_snapback(p, {0, 0, 3, 0});
  EXPECT_NEAR(ours.objective, 0.5, 1e-4);
  EXPECT_GE(ours.objective, sdp.lower - 1e-6);
}

}  // namespace
}  // namespace troupe::crowd
