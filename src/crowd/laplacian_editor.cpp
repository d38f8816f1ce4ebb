#include "crowd/laplacian_editor.h"
#include "base/clock.h"

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <numeric>
#include <string>
#include <utility>

#include "base/error.h"

namespace troupe::crowd {

namespace {

using SpMat = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;
using Ldlt = Eigen::SimplicialLDLT<SpMat, Eigen::Lower, Eigen::AMDOrdering<int>>;
using Triplet = Eigen::Triplet<double, int>;
using base::Clock;

using base::ms_since;

bool finite(Vec2 a) { return std::isfinite(a.x) && std::isfinite(a.y); }

// A 2×2 block [[a, b], [c, d]] of a constraint row.
struct Mat2 {
  double a = 0, b = 0, c = 0, d = 0;
};

Mat2 scaled_identity(double s) { return {s, 0, 0, s}; }
// s·I + r·R90 = [[s, −r], [r, s]]: a similarity of the plane.
Mat2 similarity(double s, double r) { return {s, -r, r, s}; }
Mat2 operator+(Mat2 m, Mat2 n) { return {m.a + n.a, m.b + n.b, m.c + n.c, m.d + n.d}; }
Mat2 operator*(Mat2 m, double s) { return {m.a * s, m.b * s, m.c * s, m.d * s}; }
Vec2 apply(Mat2 m, Vec2 v) { return {m.a * v.x + m.b * v.y, m.c * v.x + m.d * v.y}; }
Vec2 apply_transposed(Mat2 m, Vec2 v) { return {m.a * v.x + m.c * v.y, m.b * v.x + m.d * v.y}; }
// mᵀ·n
Mat2 transposed_times(Mat2 m, Mat2 n) {
  return {m.a * n.a + m.c * n.c, m.a * n.b + m.c * n.d, m.b * n.a + m.d * n.c, m.b * n.b + m.d * n.d};
}
bool is_zero(Mat2 m) { return m.a == 0 && m.b == 0 && m.c == 0 && m.d == 0; }

// One 2-row constraint Σ_m B_m·p̂_{k_m} (a Laplacian coordinate, an edge or an
// interaction), with the blocks of repeated points merged.
struct BlockRow {
  struct Term {
    int point = 0;  // global point index
    Mat2 block;
  };
  std::array<Term, 6> terms{};
  int size = 0;
  Vec2 target;  // the row's value wanted (metres)

  void add(int point, Mat2 block) {
    for (int m = 0; m < size; ++m)
      if (terms[static_cast<std::size_t>(m)].point == point) {
        terms[static_cast<std::size_t>(m)].block = terms[static_cast<std::size_t>(m)].block + block;
        return;
      }
    terms[static_cast<std::size_t>(size++)] = {point, block};
  }
  // Σ_m B_m·x_{k_m} − target.
  Vec2 residual(const Eigen::VectorXd& x) const {
    Vec2 r = Vec2{} - target;
    for (int m = 0; m < size; ++m) {
      const Term& t = terms[static_cast<std::size_t>(m)];
      r = r + apply(t.block, {x[2 * t.point], x[2 * t.point + 1]});
    }
    return r;
  }
};

void add_to(Eigen::VectorXd& v, int point, Vec2 d) {
  v[2 * point] += d.x;
  v[2 * point + 1] += d.y;
}

// The lower triangle of a normal matrix Σ w²·BᵀB, 2×2 blocks per pair of
// points: blocks within two points of the diagonal (the couplings along a
// path) in a band, the rest (interactions between characters) as triplets.
class NormalMatrix {
 public:
  explicit NormalMatrix(int points) : band_(static_cast<std::size_t>(points)) {}

  // Adds w²·BᵀB of `row`; when `rhs` is given also the constant part of the
  // right-hand side of the displacement solve, −w²·Bᵀ·(B·x0 − target).
  void add_row(const BlockRow& row, double w2, const Eigen::VectorXd& x0, Eigen::VectorXd* rhs) {
    for (int m = 0; m < row.size; ++m)
      for (int n = 0; n < row.size; ++n) {
        const BlockRow::Term& tm = row.terms[static_cast<std::size_t>(m)];
        const BlockRow::Term& tn = row.terms[static_cast<std::size_t>(n)];
        if (tm.point >= tn.point) add_block(tm.point, tn.point, transposed_times(tm.block, tn.block) * w2);
      }
    if (rhs == nullptr) return;
    const Vec2 r0 = row.residual(x0);
    for (int m = 0; m < row.size; ++m) {
      const BlockRow::Term& t = row.terms[static_cast<std::size_t>(m)];
      add_to(*rhs, t.point, apply_transposed(t.block, r0) * (-w2));
    }
  }

  void add_diagonal(int point, double w2) { add_block(point, point, scaled_identity(w2)); }

  SpMat build() const {
    std::vector<Triplet> t;
    t.reserve(band_.size() * 11 + extra_.size());
    for (std::size_t g = 0; g < band_.size(); ++g) {
      const int r = 2 * static_cast<int>(g);
      const Mat2& diag = band_[g][0];
      t.emplace_back(r, r, diag.a);
      t.emplace_back(r + 1, r, diag.c);
      t.emplace_back(r + 1, r + 1, diag.d);
      for (std::size_t o = 1; o < 3 && o <= g; ++o) {
        const Mat2& m = band_[g][o];
        if (is_zero(m)) continue;
        const int c = 2 * static_cast<int>(g - o);
        t.emplace_back(r, c, m.a);
        t.emplace_back(r, c + 1, m.b);
        t.emplace_back(r + 1, c, m.c);
        t.emplace_back(r + 1, c + 1, m.d);
      }
    }
    t.insert(t.end(), extra_.begin(), extra_.end());
    const int n = 2 * static_cast<int>(band_.size());
    SpMat a(n, n);
    a.setFromTriplets(t.begin(), t.end());
    return a;
  }

 private:
  // Block (k, l) of the matrix, k ≥ l (point indices).
  void add_block(int k, int l, Mat2 m) {
    if (k - l <= 2) {
      Mat2& b = band_[static_cast<std::size_t>(k)][static_cast<std::size_t>(k - l)];
      b = b + m;
      return;
    }
    extra_.emplace_back(2 * k, 2 * l, m.a);
    extra_.emplace_back(2 * k, 2 * l + 1, m.b);
    extra_.emplace_back(2 * k + 1, 2 * l, m.c);
    extra_.emplace_back(2 * k + 1, 2 * l + 1, m.d);
  }

  std::vector<std::array<Mat2, 3>> band_;  // band_[k][o]: block (k, k − o)
  std::vector<Triplet> extra_;
};

// A soft point constraint of the solve: point `point` is moved by
// targets[target] − anchor (not moved when target < 0).
struct PointConstraint {
  int point = 0;
  int target = -1;
  Vec2 anchor;
};

// Union-find over characters.
class Groups {
 public:
  explicit Groups(std::size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0); }
  int find(int c) {
    while (parent_[static_cast<std::size_t>(c)] != c) {
      int& p = parent_[static_cast<std::size_t>(c)];
      p = parent_[static_cast<std::size_t>(p)];
      c = p;
    }
    return c;
  }
  void unite(int a, int b) { parent_[static_cast<std::size_t>(find(a))] = find(b); }

 private:
  std::vector<int> parent_;
};

// The Laplacian row of interior point i of a path (global index g0 + i):
// δ̂_i − (a_i·f̂_i + b_i·R90·f̂_i), with δ_i = a_i·f_i + b_i·R90·f_i measured
// on the path in its local frame f_i. The frame is the tangent
// p_{i+1} − p_{i−1}; where that nearly vanishes against the edges at i (a
// path turning back on itself) the longer of the two edges. Where even that
// is shorter than kMinFrame the character stands (nearly) still, its frame is
// not defined and the row keeps δ_i as it is in the world frame instead
// (δ̂_i = δ_i): a frame of a few micrometres would let the standing part
// scale and turn for free.
constexpr double kMinFrame = 1e-3;  // metres over two frames: 1.5 cm/s at 30 fps
BlockRow laplacian_row(const std::vector<Vec2>& path, int i, int g0) {
  const std::size_t k = static_cast<std::size_t>(i);
  const Vec2 prev = path[k - 1], cur = path[k], next = path[k + 1];
  const Vec2 delta = cur - (prev + next) * 0.5;
  const Vec2 tangent = next - prev, back = cur - prev, ahead = next - cur;
  int lo = i - 1, hi = i + 1;
  Vec2 f = tangent;
  if (norm(tangent) < 0.1 * std::max(norm(back), norm(ahead))) {
    if (norm(back) >= norm(ahead)) {
      hi = i;
      f = back;
    } else {
      lo = i;
      f = ahead;
    }
  }
  BlockRow row;
  row.add(g0 + i, scaled_identity(1));
  row.add(g0 + i - 1, scaled_identity(-0.5));
  row.add(g0 + i + 1, scaled_identity(-0.5));
  if (norm(f) < kMinFrame) {
    row.target = delta;
    return row;
  }
  const double f2 = dot(f, f);
  const Mat2 s = similarity(dot(delta, f) / f2, dot(delta, rot90(f)) / f2);
  row.add(g0 + hi, s * -1.0);
  row.add(g0 + lo, s);
  return row;
}

// The tangent's end points of eq. 4.1 at point k of a path of n points.
std::pair<int, int> tangent_ends(int k, int n) { return {k == 0 ? 0 : k - 1, k == n - 1 ? k : k + 1}; }

// Eq. 4.1, one way: p^a_i − p^b_j − (o_x·I + o_y·R90)·(p^b_hi − p^b_lo).
BlockRow interaction_row(int ga, int gb0, int j, int nb, double ox, double oy) {
  const auto [lo, hi] = tangent_ends(j, nb);
  const Mat2 s = similarity(ox, oy);
  BlockRow row;
  row.add(ga, scaled_identity(1));
  row.add(gb0 + j, scaled_identity(-1));
  row.add(gb0 + hi, s * -1.0);
  row.add(gb0 + lo, s);
  return row;
}

BlockRow edge_row(int g) {
  BlockRow row;
  row.add(g + 1, scaled_identity(1));
  row.add(g, scaled_identity(-1));
  return row;
}

std::string point_name(PointRef p) {
  return "character " + std::to_string(p.character) + " point " + std::to_string(p.index);
}

}  // namespace

struct LaplacianSystem {
  std::vector<int> base;   // global index of each character's path[0]
  std::vector<int> sizes;  // #F of each character
  Eigen::VectorXd x0;      // 2·#P: the paths at begin_drag, metres
  std::vector<SpatialInteraction> spatial;
  std::vector<PointConstraint> constraints;  // handles, then gauge handles
  int handles = 0;                           // the user's, constraints[0, handles)
  Ldlt step1, step2;
  Eigen::VectorXd rhs1_const, rhs2_const;  // 2·#P
  Eigen::VectorXd rhs, u1, u2;             // 2·#P scratch of the drag updates
  LaplacianSetup setup;

  int points() const { return static_cast<int>(x0.size() / 2); }
  Vec2 at(const Eigen::VectorXd& v, int g) const { return {v[2 * g], v[2 * g + 1]}; }
};

namespace {

void check_handles(const Scene& scene, const std::vector<LaplacianHandle>& handles) {
  const auto name = [&](std::size_t h) {
    return "begin_drag: handle " + std::to_string(h) + " (" + point_name(handles[h].point) + ")";
  };
  for (std::size_t h = 0; h < handles.size(); ++h) {
    const PointRef p = handles[h].point;
    if (p.character < 0 || p.character >= static_cast<long long>(scene.characters.size()))
      throw base::Error(name(h) + ": names no character (the scene has " + std::to_string(scene.characters.size()) +
                        ")");
    const std::size_t n = scene.characters[static_cast<std::size_t>(p.character)].path.size();
    if (p.index < 0 || p.index >= static_cast<long long>(n))
      throw base::Error(name(h) + ": is not a path point (the character has " + std::to_string(n) + " points)");
    if (!finite(handles[h].target)) throw base::Error(name(h) + ": the target is not finite");
  }
  std::vector<std::pair<std::pair<int, int>, std::size_t>> order;  // ((character, index), handle)
  order.reserve(handles.size());
  for (std::size_t h = 0; h < handles.size(); ++h)
    order.push_back({{handles[h].point.character, handles[h].point.index}, h});
  std::sort(order.begin(), order.end());
  for (std::size_t k = 1; k < order.size(); ++k)
    if (order[k].first == order[k - 1].first)
      throw base::Error(name(order[k].second) + ": the same point is already handle " +
                        std::to_string(order[k - 1].second));
}

void copy_paths(const Scene& scene, LaplacianSystem& s) {
  const std::size_t nc = scene.characters.size();
  s.base.resize(nc);
  s.sizes.resize(nc);
  int g = 0;
  for (std::size_t c = 0; c < nc; ++c) {
    s.base[c] = g;
    s.sizes[c] = static_cast<int>(scene.characters[c].path.size());
    g += s.sizes[c];
  }
  s.x0.resize(2 * g);
  for (std::size_t c = 0; c < nc; ++c)
    for (std::size_t k = 0; k < scene.characters[c].path.size(); ++k) {
      const Vec2 p = scene.characters[c].path[k];
      s.x0[2 * (s.base[c] + static_cast<int>(k))] = p.x;
      s.x0[2 * (s.base[c] + static_cast<int>(k)) + 1] = p.y;
    }
  s.spatial = scene.spatial;
}

int global(const LaplacianSystem& s, PointRef p) { return s.base[static_cast<std::size_t>(p.character)] + p.index; }

// Handles, then the gauge handles of the groups with fewer than two handle
// points (see the header): on every point of such a group. Characters are
// grouped by the interactions that tie their relative similarity (non-zero
// offsets and weight).
void make_constraints(const std::vector<LaplacianHandle>& handles, bool interactions, LaplacianSystem& s) {
  const std::size_t nc = s.base.size();
  Groups groups(nc);
  for (const SpatialInteraction& it : s.spatial)
    if (interactions && (it.cx != 0 || it.cy != 0 || it.dx != 0 || it.dy != 0)) groups.unite(it.a, it.b);
  std::vector<std::vector<int>> members(nc), group_handles(nc);
  for (std::size_t c = 0; c < nc; ++c)
    members[static_cast<std::size_t>(groups.find(static_cast<int>(c)))].push_back(static_cast<int>(c));
  s.constraints.clear();
  s.handles = static_cast<int>(handles.size());
  for (const LaplacianHandle& h : handles) {
    const int g = global(s, h.point);
    const int target = static_cast<int>(s.constraints.size());
    const std::size_t group = static_cast<std::size_t>(groups.find(h.point.character));
    group_handles[group].push_back(static_cast<int>(s.constraints.size()));
    s.constraints.push_back({g, target, s.at(s.x0, g)});
  }
  int ngroups = 0, gauge = 0;
  for (std::size_t r = 0; r < nc; ++r) {
    if (members[r].empty()) continue;
    ++ngroups;
    const std::vector<int>& hs = group_handles[r];
    if (hs.size() >= 2) continue;
    // No handle: every point stays; one: every point follows its translation.
    const PointConstraint h =
        hs.empty() ? PointConstraint{-1, -1, {}} : s.constraints[static_cast<std::size_t>(hs.front())];
    for (const int c : members[r])
      for (int k = 0; k < s.sizes[static_cast<std::size_t>(c)]; ++k) {
        const int g = s.base[static_cast<std::size_t>(c)] + k;
        if (g == h.point) continue;
        s.constraints.push_back({g, h.target, h.anchor});
        ++gauge;
      }
  }
  s.setup.groups = ngroups;
  s.setup.gauge_handles = gauge;
}

// The factor (squared) on the weight of an interaction row with offsets
// (o_x, o_y): 1 up to a tangent gain ‖o‖ of kMaxGain, (kMaxGain/‖o‖)² above.
// Eq. 4.1's offsets are in units of the tangent p_{k+1} − p_{k−1}, so a
// partner that nearly stands still (imported scenes: a pedestrian standing
// in a group) gets offsets of 10⁵ and more; such a row at full weight would
// swamp the system (entries of 10¹⁴) while its frame is hardly defined.
constexpr double kMaxGain = 100;  // an offset of 1 m to a partner walking 0.15 m/s at 30 fps
double gain_weight(double ox, double oy) {
  const double g = std::hypot(ox, oy);
  return g <= kMaxGain ? 1.0 : (kMaxGain / g) * (kMaxGain / g);
}

// The rows shared by both steps: interactions (w_m) and point constraints (w_c).
void add_constraint_rows(const LaplacianSystem& s, const LaplacianWeights& w, NormalMatrix& m, Eigen::VectorXd& rhs) {
  const double wm2 = w.interaction * w.interaction;
  for (const SpatialInteraction& it : s.spatial) {
    const int ga = s.base[static_cast<std::size_t>(it.a)], gb = s.base[static_cast<std::size_t>(it.b)];
    const int na = s.sizes[static_cast<std::size_t>(it.a)], nb = s.sizes[static_cast<std::size_t>(it.b)];
    m.add_row(interaction_row(ga + it.i, gb, it.j, nb, it.cx, it.cy), wm2 * gain_weight(it.cx, it.cy), s.x0, &rhs);
    m.add_row(interaction_row(gb + it.j, ga, it.i, na, it.dx, it.dy), wm2 * gain_weight(it.dx, it.dy), s.x0, &rhs);
  }
  for (const PointConstraint& c : s.constraints) m.add_diagonal(c.point, w.handle * w.handle);
}

SpMat assemble_step1(LaplacianSystem& s, const LaplacianWeights& w) {
  NormalMatrix m(s.points());
  s.rhs1_const = Eigen::VectorXd::Zero(s.x0.size());
  std::vector<Vec2> path;
  for (std::size_t c = 0; c < s.base.size(); ++c) {
    path.resize(static_cast<std::size_t>(s.sizes[c]));
    for (int k = 0; k < s.sizes[c]; ++k) path[static_cast<std::size_t>(k)] = s.at(s.x0, s.base[c] + k);
    for (int i = 1; i + 1 < s.sizes[c]; ++i) m.add_row(laplacian_row(path, i, s.base[c]), 1.0, s.x0, &s.rhs1_const);
  }
  add_constraint_rows(s, w, m, s.rhs1_const);
  return m.build();
}

SpMat assemble_step2(LaplacianSystem& s, const LaplacianWeights& w) {
  NormalMatrix m(s.points());
  s.rhs2_const = Eigen::VectorXd::Zero(s.x0.size());
  for (std::size_t c = 0; c < s.base.size(); ++c)
    for (int k = 0; k + 1 < s.sizes[c]; ++k) m.add_row(edge_row(s.base[c] + k), 1.0, s.x0, nullptr);
  add_constraint_rows(s, w, m, s.rhs2_const);
  return m.build();
}

void factorize(Ldlt& ldlt, const SpMat& a, const char* step) {
  ldlt.compute(a);
  bool ok = ldlt.info() == Eigen::Success;
  if (ok) {
    const Eigen::VectorXd& d = ldlt.vectorD();
    const double dmax = d.cwiseAbs().maxCoeff();
    for (Eigen::Index i = 0; ok && i < d.size(); ++i) ok = std::isfinite(d[i]) && d[i] > 1e-18 * dmax;
  }
  if (!ok)
    throw base::Error(std::string("begin_drag: the ") + step +
                      " system is singular: the handles and interactions leave the shape of a group of "
                      "characters undetermined (e.g. two handles at the same place)");
}

long long factor_nonzeros(const Ldlt& ldlt) { return ldlt.matrixL().nestedExpression().nonZeros(); }

// The right-hand side of the point constraints: w_c²·(q − p) at each.
void add_constraint_rhs(const LaplacianSystem& s, const std::vector<Vec2>& targets, double wc2, Eigen::VectorXd& rhs) {
  for (const PointConstraint& c : s.constraints)
    if (c.target >= 0) add_to(rhs, c.point, (targets[static_cast<std::size_t>(c.target)] - c.anchor) * wc2);
}

// Step 2's right-hand side of the edges, Dᵀ·(R_k·e_k − e_k), with R_k the
// rotation of edge k in the step 1 result (the previous edge's where that
// edge collapsed).
void add_edge_rhs(const LaplacianSystem& s, Eigen::VectorXd& rhs) {
  for (std::size_t c = 0; c < s.base.size(); ++c) {
    double cs = 1, sn = 0;
    for (int k = 0; k + 1 < s.sizes[c]; ++k) {
      const int g = s.base[c] + k;
      const Vec2 e = s.at(s.x0, g + 1) - s.at(s.x0, g);
      const Vec2 moved = e + s.at(s.u1, g + 1) - s.at(s.u1, g);
      const double rc = dot(e, moved), rs = cross(e, moved), r = std::hypot(rc, rs);
      if (r > 1e-18 * dot(e, e) && r > 0) {
        cs = rc / r;
        sn = rs / r;
      }
      const Vec2 d = Vec2{cs * e.x - sn * e.y, sn * e.x + cs * e.y} - e;
      add_to(rhs, g + 1, d);
      add_to(rhs, g, d * -1.0);
    }
  }
}

void check_targets(const LaplacianSystem& s, const std::vector<Vec2>& targets, const Scene& out) {
  if (static_cast<int>(targets.size()) != s.handles)
    throw base::Error("drag: " + std::to_string(targets.size()) + " targets for " + std::to_string(s.handles) +
                      " handles");
  for (std::size_t t = 0; t < targets.size(); ++t)
    if (!finite(targets[t]))
      throw base::Error("drag: target " + std::to_string(t) + " is not finite (" + std::to_string(targets[t].x) + ", " +
                        std::to_string(targets[t].y) + ")");
  if (out.characters.size() != s.base.size())
    throw base::Error("drag: the output scene has " + std::to_string(out.characters.size()) +
                      " characters, the drag began on " + std::to_string(s.base.size()));
  for (std::size_t c = 0; c < s.base.size(); ++c)
    if (static_cast<int>(out.characters[c].path.size()) != s.sizes[c])
      throw base::Error("drag: character " + std::to_string(c) + " of the output scene has " +
                        std::to_string(out.characters[c].path.size()) + " path points, the drag began with " +
                        std::to_string(s.sizes[c]));
}

// Eq. 4.1 residual, one way, on positions x (metres).
double interaction_residual(const Eigen::VectorXd& x, int ga, int gb0, int j, int nb, double ox, double oy) {
  return norm(interaction_row(ga, gb0, j, nb, ox, oy).residual(x));
}

void measure(const LaplacianSystem& s, const std::vector<Vec2>& targets, const Eigen::VectorXd& x,
             LaplacianDragResult& r) {
  for (std::size_t h = 0; h < static_cast<std::size_t>(s.handles); ++h) {  // not the gauge handles
    const PointConstraint& c = s.constraints[h];
    const Vec2 q = targets[static_cast<std::size_t>(c.target)];
    r.max_handle_error_m = std::max(r.max_handle_error_m, norm(s.at(x, c.point) - q));
  }
  for (const SpatialInteraction& it : s.spatial) {
    const int ga = s.base[static_cast<std::size_t>(it.a)], gb = s.base[static_cast<std::size_t>(it.b)];
    const int na = s.sizes[static_cast<std::size_t>(it.a)], nb = s.sizes[static_cast<std::size_t>(it.b)];
    r.max_interaction_residual_m =
        std::max({r.max_interaction_residual_m, interaction_residual(x, ga + it.i, gb, it.j, nb, it.cx, it.cy),
                  interaction_residual(x, gb + it.j, ga, it.i, na, it.dx, it.dy)});
  }
  for (std::size_t c = 0; c < s.base.size(); ++c)
    for (int k = 0; k + 1 < s.sizes[c]; ++k) {
      const int g = s.base[c] + k;
      const double len0 = norm(s.at(s.x0, g + 1) - s.at(s.x0, g));
      if (len0 >= kMinFrame)
        r.max_edge_length_change =
            std::max(r.max_edge_length_change, std::fabs(norm(s.at(x, g + 1) - s.at(x, g)) / len0 - 1));
    }
}

}  // namespace

LaplacianEditor::LaplacianEditor(LaplacianWeights weights) : weights_(weights) {}
LaplacianEditor::~LaplacianEditor() = default;
LaplacianEditor::LaplacianEditor(LaplacianEditor&&) noexcept = default;
LaplacianEditor& LaplacianEditor::operator=(LaplacianEditor&&) noexcept = default;

bool LaplacianEditor::dragging() const { return state_ != nullptr; }

const LaplacianSetup& LaplacianEditor::setup() const {
  static const LaplacianSetup none{};
  return state_ ? state_->setup : none;
}

LaplacianSetup LaplacianEditor::begin_drag(const Scene& scene, const std::vector<LaplacianHandle>& handles) {
  if (!(std::isfinite(weights_.handle) && weights_.handle > 0 && std::isfinite(weights_.interaction) &&
        weights_.interaction >= 0))
    throw base::Error(
        "begin_drag: weights must be finite, the handle weight positive and the interaction weight "
        "not negative");
  const Clock::time_point t0 = Clock::now();
  validate(scene);
  check_handles(scene, handles);
  auto s = std::make_unique<LaplacianSystem>();
  copy_paths(scene, *s);
  make_constraints(handles, weights_.interaction > 0, *s);
  const SpMat a1 = assemble_step1(*s, weights_);
  const SpMat a2 = assemble_step2(*s, weights_);
  s->setup.assemble_ms = ms_since(t0);
  const Clock::time_point t1 = Clock::now();
  factorize(s->step1, a1, "step 1 (shape)");
  factorize(s->step2, a2, "step 2 (scale compensation)");
  s->setup.factorize_ms = ms_since(t1);
  s->setup.unknowns = s->x0.size();
  s->setup.matrix_nonzeros = a1.nonZeros();
  s->setup.factor_nonzeros = factor_nonzeros(s->step1) + factor_nonzeros(s->step2);
  s->rhs.resize(s->x0.size());
  s->u1.resize(s->x0.size());
  s->u2.resize(s->x0.size());
  state_ = std::move(s);
  return state_->setup;
}

LaplacianDragResult LaplacianEditor::drag(const std::vector<Vec2>& targets, Scene& out) {
  if (!state_) throw base::Error("drag: no drag begun (call begin_drag first)");
  LaplacianSystem& s = *state_;
  check_targets(s, targets, out);
  const double wc2 = weights_.handle * weights_.handle;
  LaplacianDragResult r;
  const Clock::time_point t0 = Clock::now();
  s.rhs = s.rhs1_const;
  add_constraint_rhs(s, targets, wc2, s.rhs);
  s.u1 = s.step1.solve(s.rhs);
  s.rhs = s.rhs2_const;
  add_constraint_rhs(s, targets, wc2, s.rhs);
  add_edge_rhs(s, s.rhs);
  s.u2 = s.step2.solve(s.rhs);
  r.solve_ms = ms_since(t0);
  s.u2 += s.x0;  // the new positions
  if (!s.u2.allFinite()) throw base::Error("drag: the solution is not finite (targets too far away?)");
  measure(s, targets, s.u2, r);
  for (std::size_t c = 0; c < s.base.size(); ++c)
    for (int k = 0; k < s.sizes[c]; ++k)
      out.characters[c].path[static_cast<std::size_t>(k)] = s.at(s.u2, s.base[c] + k);
  r.total_ms = ms_since(t0);
  return r;
}

}  // namespace troupe::crowd
