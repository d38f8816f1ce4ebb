// Snapback (eq. 4.8) by its two solvers: ADMM on the QCQP
// (crowd/snapback.h) and the SDP relaxation the thesis solved instead
// (eq. 4.9, Shor's relaxation by CSDP, crowd/snapback_sdp.h).
//
// The relaxation's optimum is a lower bound on every feasible snapback
// result. On small cages (4–8 boundary vertices, no interior vertices) and
// a 40-vertex cage with interior vertices, dragged until edges leave
// [0.5, 2], the tests check that both solvers meet every bound, never lie
// below the bound and are within a measured gap of it, and print the
// figures; and that the SDP solver refuses bad problems, prints nothing,
// reads no param.csdp and writes no file.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "base/error.h"
#include "crowd/cage.h"
#include "crowd/cage_binding.h"
#include "crowd/polygon.h"
#include "crowd/snapback.h"
#include "crowd/snapback_sdp.h"
#include "crowd/spatial_editor.h"
#include "test_support.h"

namespace troupe::crowd {
namespace {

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

// Both solvers on one dragged cage: the editor's problem before release,
// ADMM through release() (what the editor does) and the SDP solver on the
// same problem.
struct Outcome {
  double admm = 0, sdp = 0, bound = 0;
  double admm_violation = 0, sdp_violation = 0;
  double relaxed_violation = 0, rank_one_ratio = 0;
  double min_before = 0, max_before = 0;
  double admm_ms = 0, sdp_ms = 0;
  int vertices = 0, edges = 0, status = -1;
  std::string rounding;
  double admm_gap() const { return (admm - bound) / std::abs(bound); }
  double sdp_gap() const { return (sdp - bound) / std::abs(bound); }
};

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

Outcome run_case(const Case& c, const TriangulateOptions& tri = TriangulateOptions{-1}) {
  Outcome o;
  const Scene scene = scene_through(c.boundary);
  const CageMesh mesh = triangulate_cage(c.boundary, tri);
  for (std::size_t i = 0; i < c.boundary.size(); ++i) EXPECT_EQ(mesh.vertices[i], c.boundary[i]) << c.name;
  o.vertices = static_cast<int>(mesh.vertices.size());
  o.edges = static_cast<int>(mesh.edges.size());
  const CageBinding binding = bind_cage(scene, CageShape{CageDomain::space, c.boundary});
  SpatialEditor editor;
  editor.begin(scene, mesh, binding, c.handles);
  std::vector<Vec2> targets;
  for (const SpatialHandle& h : c.handles) targets.push_back(h.target);
  editor.solve(targets);

  const SnapbackProblem problem = editor.snapback_problem();
  std::vector<double> x0;
  for (const Vec2& v : editor.deformed()) x0.push_back(v.x), x0.push_back(v.y);
  auto t0 = std::chrono::steady_clock::now();
  const SnapbackStats st = editor.release();
  o.admm_ms = ms_since(t0);
  EXPECT_TRUE(st.needed) << c.name << ": the drag should push an edge out of [0.5, 2]";
  EXPECT_EQ(st.algorithm, SnapbackAlgorithm::admm) << c.name;
  EXPECT_TRUE(std::isnan(st.lower_bound)) << c.name << ": ADMM gives no bound";
  o.min_before = st.min_ratio_before, o.max_before = st.max_ratio_before;
  EXPECT_TRUE(o.min_before < 0.5 || o.max_before > 2) << c.name;

  // ADMM's result: feasible, and its objective is the problem's at it.
  std::vector<double> x;
  for (const Vec2& v : editor.deformed()) x.push_back(v.x), x.push_back(v.y);
  for (double r : edge_ratios(mesh, editor.deformed())) {
    EXPECT_GE(r, 0.5 - 1e-3) << c.name;
    EXPECT_LE(r, 2 + 1e-3) << c.name;
  }
  o.admm_violation = problem.max_violation(x);
  EXPECT_LE(o.admm_violation, 1e-5) << c.name;
  o.admm = problem.objective(x);
  EXPECT_NEAR(o.admm, st.objective, 1e-9 * std::max(1.0, std::abs(o.admm))) << c.name;

  // The SDP solver on the same problem: solved, feasible, not below its bound.
  t0 = std::chrono::steady_clock::now();
  const SnapbackSdpSolution sdp = solve_snapback_sdp(problem, x0);
  o.sdp_ms = ms_since(t0);
  o.status = sdp.status;
  EXPECT_EQ(sdp.status, 0) << c.name << ": CSDP did not solve the relaxation";
  EXPECT_TRUE(std::isfinite(sdp.lower_bound)) << c.name;
  // Primal and dual objectives agree at CSDP's accuracy.
  EXPECT_NEAR(sdp.lower_bound, sdp.relaxation_objective, 1e-5 * std::max(1.0, std::abs(sdp.lower_bound))) << c.name;
  EXPECT_EQ(sdp.x.size(), x0.size()) << c.name;
  if (sdp.x.size() != x0.size()) return o;
  o.sdp_violation = problem.max_violation(sdp.x);
  EXPECT_LE(o.sdp_violation, 1e-5) << c.name;
  EXPECT_NEAR(sdp.max_violation, std::max(0.0, o.sdp_violation), 1e-15) << c.name;
  std::vector<Vec2> placed;
  for (std::size_t i = 0; i < sdp.x.size(); i += 2) placed.push_back({sdp.x[i], sdp.x[i + 1]});
  for (double r : edge_ratios(mesh, placed)) {
    EXPECT_GE(r, 0.5 - 1e-3) << c.name;
    EXPECT_LE(r, 2 + 1e-3) << c.name;
  }
  o.sdp = problem.objective(sdp.x);
  EXPECT_NEAR(o.sdp, sdp.objective, 1e-9 * std::max(1.0, std::abs(o.sdp))) << c.name;
  o.bound = sdp.lower_bound;
  o.relaxed_violation = sdp.relaxed_violation;
  o.rank_one_ratio = sdp.rank_one_ratio;
  o.rounding = sdp.rounding;
  // The bound is a lower bound on both feasible results.
  EXPECT_LE(o.bound, o.admm + 1e-6 * std::abs(o.admm)) << c.name;
  EXPECT_LE(o.bound, o.sdp + 1e-6 * std::abs(o.sdp)) << c.name;
  return o;
}

void print_header() {
  std::printf("%-28s %5s %5s %7s %7s %11s %11s %11s %9s %9s %10s %9s %9s %9s\n", "case", "verts", "edges", "ratio<",
              "ratio>", "ADMM", "SDP", "SDP bound", "ADMM gap", "SDP gap", "Y: l2/l1", "relaxed v", "ADMM ms",
              "SDP ms");
}
void print_row(const char* name, const Outcome& o) {
  std::printf("%-28s %5d %5d %7.3f %7.3f %11.6g %11.6g %11.6g %8.3f%% %8.3f%% %10.2g %9.2g %9.2f %9.2f\n", name,
              o.vertices, o.edges, o.min_before, o.max_before, o.admm, o.sdp, o.bound, 100 * o.admm_gap(),
              100 * o.sdp_gap(), o.rank_one_ratio, o.relaxed_violation, o.admm_ms, o.sdp_ms);
  std::fflush(stdout);
}

// Measured gaps (docs/crowd.md): ADMM ≤ 0.15% when cages are stretched,
// 3.6% on the flattened hexagon, where the lower length bounds (the
// non-convex part) are active; 5% leaves room above the largest. The
// relaxation is tight on all six cases (Y of rank one, its x feasible), so
// the SDP solver's rounded x is the global optimum: within 1e-5 of the bound.
constexpr double kMaxAdmmGap = 0.05;
constexpr double kMaxSdpGapWhenTight = 1e-5;

TEST(SnapbackSdp, BothSolversMeetEveryBoundAndStayAboveTheRelaxationBound) {
  print_header();
  for (const Case& c : cases()) {
    const Outcome o = run_case(c);
    print_row(c.name, o);
    EXPECT_GE(o.admm_gap(), -1e-6) << c.name;
    EXPECT_LT(o.admm_gap(), kMaxAdmmGap) << c.name;
    EXPECT_LT(o.rank_one_ratio, 1e-4) << c.name << ": the relaxation was tight on every case measured";
    EXPECT_GE(o.sdp_gap(), -1e-6) << c.name;
    EXPECT_LT(o.sdp_gap(), kMaxSdpGapWhenTight) << c.name;
  }
}

// A cage of the thesis's largest size: 40 boundary vertices (a wobbly
// circle of 5 m radius) and the interior vertices of the automatic grid,
// one side pulled far out and the opposite side pinned.
TEST(SnapbackSdp, FortyVertexCageWithInteriorVertices) {
  Case c{"40-gon + interior, pulled", {}, {}};
  for (int k = 0; k < 40; ++k) {
    const double a = 2 * M_PI * k / 40, r = 5 + 0.6 * std::sin(3 * a) + 0.3 * std::cos(7 * a);
    c.boundary.push_back({r * std::cos(a), r * std::sin(a)});
  }
  for (int k : {18, 20, 22}) c.handles.push_back(at(k, c.boundary[k]));
  for (int k : {0, 2}) c.handles.push_back(at(k, c.boundary[k] + Vec2{9, 4}));
  print_header();
  const Outcome o = run_case(c, TriangulateOptions{0});
  print_row(c.name, o);
  EXPECT_GT(o.vertices, 40) << "the automatic grid adds interior vertices";
  EXPECT_GE(o.admm_gap(), -1e-6);
  EXPECT_LT(o.admm_gap(), kMaxAdmmGap);
  EXPECT_GE(o.sdp_gap(), -1e-6);
  EXPECT_LT(o.sdp_gap(), kMaxAdmmGap);
}

// The relaxation on a problem whose answer is known: one edge of rest
// length 1 whose ends are pulled to 3 m apart (x0 = 0, x1 = 3 on a line)
// with lengths allowed in [0.5, 2]: the optimum puts them 2 m apart
// symmetrically, objective 2·0.5² = 0.5, and the relaxation is exact.
SnapbackProblem one_edge() {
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
  return p;
}

TEST(SnapbackSdp, RelaxationOfOneEdgeIsExact) {
  const SnapbackProblem p = one_edge();
  const SnapbackSdpSolution sdp = solve_snapback_sdp(p, {0, 0, 3, 0});
  ASSERT_EQ(sdp.status, 0);
  EXPECT_NEAR(sdp.lower_bound, 0.5, 1e-6);
  ASSERT_EQ(sdp.x.size(), 4u);
  EXPECT_NEAR(sdp.x[0], 0.5, 1e-4);
  EXPECT_NEAR(sdp.x[1], 0.0, 1e-4);
  EXPECT_NEAR(sdp.x[2], 2.5, 1e-4);
  EXPECT_NEAR(sdp.x[3], 0.0, 1e-4);
  EXPECT_NEAR(sdp.objective, 0.5, 1e-5);
  EXPECT_GE(sdp.objective, sdp.lower_bound - 1e-7);  // the bound holds to CSDP's accuracy
  EXPECT_LE(sdp.max_violation, 1e-5);
  EXPECT_LT(sdp.rank_one_ratio, 1e-6);
  const SnapbackSolution ours = solve_snapback(p, {0, 0, 3, 0});
  EXPECT_NEAR(ours.objective, 0.5, 1e-4);
  EXPECT_GE(ours.objective, sdp.lower_bound - 1e-6);
}

// Far from the origin (a thousand cage sizes away) and in other units the
// same problem has the same answer: the solver centres and scales it for
// CSDP.
TEST(SnapbackSdp, AnswerDoesNotDependOnWhereOrHowLargeTheCageIs) {
  for (const double scale : {1e-2, 1.0, 1e3})
    for (const double shift : {0.0, 1e3 * scale}) {
      SnapbackProblem p = one_edge();
      // x = shift + scale·u: f(u) = ‖u0‖² + ‖u1 − (3,0)‖² as a function of x.
      const double a = 1 / (scale * scale);
      for (int i = 0; i < 4; ++i) p.S0[i * 4 + i] = a;
      p.s0 = {-2 * a * shift, -2 * a * shift, -2 * a * (shift + 3 * scale), -2 * a * shift};
      p.c0 = a * (shift * shift * 3 + (shift + 3 * scale) * (shift + 3 * scale));
      p.lo = {0.25 * scale * scale};
      p.hi = {4 * scale * scale};
      const SnapbackSdpSolution sdp = solve_snapback_sdp(p, {shift, shift, shift + 3 * scale, shift});
      ASSERT_EQ(sdp.status, 0) << scale << " " << shift;
      EXPECT_NEAR(sdp.lower_bound, 0.5, 1e-5) << scale << " " << shift;
      EXPECT_NEAR(sdp.objective, 0.5, 1e-4) << scale << " " << shift;
      EXPECT_NEAR(sdp.x[0], shift + 0.5 * scale, 1e-4 * scale) << scale << " " << shift;
      EXPECT_NEAR(sdp.x[2], shift + 2.5 * scale, 1e-4 * scale) << scale << " " << shift;
    }
}

// A relaxation that is not tight: both ends of one edge drawn to the same
// point a = (1, 2), moving in x costing 100 times moving in y, while the
// edge must be at least 1 long. The optimum parts them along y (f = ½);
// the relaxation's Y mixes the two ways round (rank 2), so its mean puts
// both ends on a, which meets no bound, and its leading eigenvector is
// that mean. The feasibility pass alone parts coincident ends along x
// (f = 50); the Gaussian samples of the rounding find the optimum.
TEST(SnapbackSdp, RelaxationThatIsNotTightIsRoundedBySampling) {
  SnapbackProblem p;
  p.n = 4;
  p.S0.assign(16, 0.0);
  const double w[4] = {100, 1, 100, 1};
  for (int i = 0; i < 4; ++i) p.S0[i * 4 + i] = w[i];
  p.s0 = {-200, -4, -200, -4};  // −2·W·(a, a)
  p.c0 = 208;                   // (a, a)ᵀ·W·(a, a)
  p.edges = {{0, 1}};
  p.lo = {1};
  p.hi = {4};
  const std::vector<double> x0{1, 2, 1.01, 2};
  const SnapbackSdpSolution sdp = solve_snapback_sdp(p, x0);
  ASSERT_EQ(sdp.status, 0);
  EXPECT_NEAR(sdp.lower_bound, 0.5, 1e-6);
  EXPECT_GT(sdp.rank_one_ratio, 0.01) << "the relaxation mixes the two ways round";
  EXPECT_GT(sdp.relaxed_violation, 0.5) << "Y's mean puts both ends on a";
  EXPECT_EQ(sdp.rounding, "Gaussian sample");
  EXPECT_LE(sdp.max_violation, 1e-5);
  EXPECT_GE(sdp.objective, sdp.lower_bound - 1e-6);
  EXPECT_LT(sdp.objective, 0.5 * 1.01);
  EXPECT_NEAR(std::abs(sdp.x[3] - sdp.x[1]), 1.0, 1e-4) << "parted along y";
  SnapbackSdpOptions none;
  none.samples = 0;
  const SnapbackSdpSolution plain = solve_snapback_sdp(p, x0, none);
  EXPECT_LE(plain.max_violation, 1e-5) << "the feasibility pass parts coincident ends";
  EXPECT_GT(plain.objective, 10 * sdp.objective) << plain.rounding;
  std::printf("not tight: bound %.6g, Y: l2/l1 %.3g, rounded %.6g (%s), without samples %.6g (%s)\n", sdp.lower_bound,
              sdp.rank_one_ratio, sdp.objective, sdp.rounding.c_str(), plain.objective, plain.rounding.c_str());
}

// CSDP prints every iteration unless its print level is 0, and its
// easy_sdp takes that level from ./param.csdp: the solver passes its own
// parameters, so a param.csdp asking for output changes nothing, nothing
// is printed and no file appears.
TEST(SnapbackSdp, PrintsNothingReadsNoParamFileWritesNoFile) {
  test::ScratchDir dir("sdp-cwd");
  std::ofstream(dir.file("param.csdp")) << "printlevel=3\nmaxiter=1\n";
  const auto before = std::filesystem::current_path();
  std::filesystem::current_path(dir.path());
  testing::internal::CaptureStdout();
  SnapbackSdpSolution sdp;
  std::string error;
  try {
    sdp = solve_snapback_sdp(one_edge(), {0, 0, 3, 0});
  } catch (const std::exception& e) {
    error = e.what();
  }
  std::fflush(stdout);
  const std::string out = testing::internal::GetCapturedStdout();
  std::filesystem::current_path(before);
  EXPECT_EQ(error, "");
  EXPECT_EQ(out, "");
  EXPECT_EQ(sdp.status, 0) << "maxiter=1 from param.csdp would have stopped it";
  int files = 0;
  for (const auto& f : std::filesystem::directory_iterator(dir.path())) ++files, (void)f;
  EXPECT_EQ(files, 1) << "only param.csdp";
}

TEST(SnapbackSdp, RefusesBadProblemsWithClearMessages) {
  const auto error = [](const SnapbackProblem& p, const std::vector<double>& x0) {
    return test::error_of([&] { solve_snapback_sdp(p, x0); });
  };
  const std::vector<double> x0{0, 0, 3, 0};
  SnapbackProblem p = one_edge();
  p.s0.pop_back();
  EXPECT_EQ(error(p, x0), "snapback sdp: inconsistent problem sizes");
  EXPECT_EQ(error(one_edge(), {0, 0, 3}), "snapback sdp: inconsistent problem sizes");
  p = one_edge();
  p.edges = {{0, 2}};
  EXPECT_EQ(error(p, x0), "snapback sdp: edge 0 names a vertex that does not exist");
  p = one_edge();
  p.lo = {5};
  EXPECT_EQ(error(p, x0), "snapback sdp: edge 0 has invalid bounds");
  p = one_edge();
  p.S0[1] = 0.5;
  EXPECT_EQ(error(p, x0), "snapback sdp: the objective's matrix S0 is not symmetric (entries 0, 1)");
  p = one_edge();
  p.c0 = NAN;
  EXPECT_EQ(error(p, x0), "snapback sdp: the objective is not finite");
  EXPECT_EQ(error(one_edge(), {0, 0, 3, INFINITY}), "snapback sdp: the start point is not finite");
  // Three vertices whose lengths break the triangle inequality (1 + 1 < 3):
  // no placement, in any dimension, meets the bounds.
  SnapbackProblem tri;
  tri.n = 6;
  tri.S0.assign(36, 0.0);
  for (int i = 0; i < 6; ++i) tri.S0[i * 6 + i] = 1;
  tri.s0.assign(6, 0.0);
  tri.edges = {{0, 1}, {1, 2}, {0, 2}};
  tri.lo = {0.81, 0.81, 8.1};
  tri.hi = {1.21, 1.21, 9.9};
  EXPECT_NE(error(tri, {0, 0, 1, 0, 2, 0}).find("snapback sdp: the relaxation is infeasible"), std::string::npos);
  // Too large for the relaxation.
  SnapbackProblem big;
  big.n = 2 * (kMaxSdpVertices + 1);
  big.S0.assign(static_cast<std::size_t>(big.n) * big.n, 0.0);
  big.s0.assign(static_cast<std::size_t>(big.n), 0.0);
  for (int i = 0; i + 1 <= kMaxSdpVertices; ++i)
    big.edges.push_back({i, i + 1}), big.lo.push_back(1), big.hi.push_back(4);
  EXPECT_EQ(error(big, std::vector<double>(static_cast<std::size_t>(big.n), 0.0)),
            "snapback sdp: the cage has 301 vertices and 300 edges; the SDP relaxation takes at most 300 and 1000 "
            "(the admm algorithm takes any size)");
}

// The editor with the sdp algorithm: release() runs the relaxation, says
// so, and gives its bound.
TEST(SnapbackSdp, EditorReleaseWithTheSdpAlgorithm) {
  const Case c = cases()[0];
  const Scene scene = scene_through(c.boundary);
  const CageMesh mesh = triangulate_cage(c.boundary);
  const CageBinding binding = bind_cage(scene, CageShape{CageDomain::space, c.boundary});
  SpatialOptions so;
  so.snapback_algorithm = SnapbackAlgorithm::sdp;
  SpatialEditor editor;
  editor.begin(scene, mesh, binding, c.handles, so);
  std::vector<Vec2> targets;
  for (const SpatialHandle& h : c.handles) targets.push_back(h.target);
  editor.solve(targets);
  const SnapbackProblem problem = editor.snapback_problem();
  const SnapbackStats st = editor.release();
  ASSERT_TRUE(st.needed);
  EXPECT_EQ(st.algorithm, SnapbackAlgorithm::sdp);
  EXPECT_EQ(st.iterations, 0);
  ASSERT_TRUE(std::isfinite(st.lower_bound));
  EXPECT_GE(st.objective, st.lower_bound - 1e-6 * std::abs(st.lower_bound));
  EXPECT_NEAR(st.objective, 46.1447, 1e-3);  // the square's optimum (docs/crowd.md)
  EXPECT_GE(st.min_ratio_after, 0.5 - 1e-3);
  EXPECT_LE(st.max_ratio_after, 2 + 1e-3);
  std::vector<double> x;
  for (const Vec2& v : editor.deformed()) x.push_back(v.x), x.push_back(v.y);
  EXPECT_NEAR(problem.objective(x), st.objective, 1e-9 * std::abs(st.objective));
}

TEST(SnapbackAlgorithm, NamesParseAndUnknownNamesAreRefused) {
  EXPECT_STREQ(snapback_algorithm_name(SnapbackAlgorithm::admm), "admm");
  EXPECT_STREQ(snapback_algorithm_name(SnapbackAlgorithm::sdp), "sdp");
  EXPECT_EQ(parse_snapback_algorithm("admm"), SnapbackAlgorithm::admm);
  EXPECT_EQ(parse_snapback_algorithm("sdp"), SnapbackAlgorithm::sdp);
  EXPECT_EQ(test::error_of([] { parse_snapback_algorithm("SDP"); }),
            "unknown snapback algorithm 'SDP' (expected admm: ADMM on the QCQP, or sdp: the thesis's SDP relaxation "
            "solved by CSDP)");
}

}  // namespace
}  // namespace troupe::crowd
