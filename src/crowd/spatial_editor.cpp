#include "crowd/spatial_editor.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <string>

#include "crowd/polygon.h"
#include "crowd/snapback_sdp.h"

namespace troupe::crowd {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// A path point as an affine function of the boundary vertices:
// p̂ = c + Σ_i w_i v̂_i (#m weights; none for a point outside the cage).
struct PointExpr {
  std::vector<double> w;
  Vec2 c;
};

PointExpr expr_of(const Scene& scene, const CageBinding& b, PointRef p) {
  PointExpr e;
  const int r = b.row(p);
  if (r < 0) {
    e.c = scene.characters[p.character].path[p.index];
    return e;
  }
  const int m = b.boundary_count();
  const float* w = b.weights_of(r);
  e.w.assign(w, w + m);
  e.c = b.base[r];
  for (int i = 0; i < m; ++i) e.c = e.c - e.w[i] * b.rest[i];
  return e;
}

// Linear rows over x = (x_0, y_0, x_1, y_1, …) accumulated densely.
struct Rows {
  int cols = 0;
  std::vector<double> a;  // row-major
  std::vector<double> rhs;
  int count() const { return static_cast<int>(rhs.size()); }
  double* add(double r) {
    rhs.push_back(r);
    a.resize(a.size() + static_cast<std::size_t>(cols), 0.0);
    return a.data() + a.size() - cols;
  }
  Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> mat() const {
    return {a.data(), count(), cols};
  }
};

// Adds s·e (a 2D point expression) to a row pair: x row gets s·w on x
// columns, y row on y columns; returns the constant it contributes.
void add_expr(double* rx, double* ry, const PointExpr& e, double s) {
  for (std::size_t i = 0; i < e.w.size(); ++i) rx[2 * i] += s * e.w[i], ry[2 * i + 1] += s * e.w[i];
}
// Adds s·R90·e: R90(x, y) = (−y, x).
void add_expr_rot(double* rx, double* ry, const PointExpr& e, double s) {
  for (std::size_t i = 0; i < e.w.size(); ++i) rx[2 * i + 1] += -s * e.w[i], ry[2 * i] += s * e.w[i];
}

int tangent_lo(int k) { return k > 0 ? k - 1 : 0; }
int tangent_hi(int k, int n) { return k + 1 < n ? k + 1 : n - 1; }

}  // namespace

struct SpatialEditor::Impl {
  SpatialOptions opt;
  int m = 0, N = 0;
  std::vector<Vec2> rest;  // #N
  std::vector<std::array<int, 3>> tris;
  std::vector<std::array<double, 3>> cot;  // per triangle, weight of edge (k, k+1)
  std::vector<std::array<int, 2>> edges;
  VectorXd x;                          // 2N current
  MatrixXd lap;                        // 2N × 2N ARAP Laplacian ⊗ I2
  Rows handles, fixed, motion;         // E_C (handles, then fixed points), E_M (4 rows per interaction)
  std::vector<PointExpr> handle_expr;  // per handle (empty w = cage vertex)
  std::vector<int> handle_vertex;
  std::vector<char> handle_pinned;  // per handle
  // E_B (eq. 4.7), one row pair per interaction: p̂a − p̂b = W_k·v̂ + cd_k
  // (x and y alike), wanted at L0_k·(p̄a − p̄b)/‖p̄a − p̄b‖.
  MatrixXd wb_mat;                 // #pairs × #m
  MatrixXd wb_mat_t;               // its transpose (#m × #pairs), rows contiguous
  std::vector<Vec2> b_cd;          // #pairs constants
  std::vector<double> b_rest_len;  // #pairs, metres
  int n_inter = 0;
  VectorXd rhs_fixed;                 // wc²Fᵀf + wm²Mᵀm (constant over a drag)
  Eigen::LLT<MatrixXd> first, later;  // without / with E_B
  MatrixXd a_later;                   // the normal matrix with E_B, for the snapback problem
  VectorXd rhs_const;                 // wc²Cᵀc + wm²Mᵀm for the current targets
  std::vector<double> rot;            // per triangle angle
  double eps = 0;
  long iteration = 0;
  bool active = false;
  int fixed_points = 0;
  std::vector<Vec2> verts;  // #N, x as points

  void sync() {
    verts.resize(static_cast<std::size_t>(N));
    for (int i = 0; i < N; ++i) verts[i] = {x[2 * i], x[2 * i + 1]};
  }

  void local_step() {
    rot.resize(tris.size());
    for (std::size_t t = 0; t < tris.size(); ++t) {
      double p00 = 0, p01 = 0, p10 = 0, p11 = 0;
      for (int k = 0; k < 3; ++k) {
        const int i = tris[t][k], j = tris[t][(k + 1) % 3];
        const Vec2 e = rest[i] - rest[j];
        const double ex = x[2 * i] - x[2 * j], ey = x[2 * i + 1] - x[2 * j + 1];
        const double c = cot[t][k];
        p00 += c * e.x * ex, p01 += c * e.x * ey, p10 += c * e.y * ex, p11 += c * e.y * ey;
      }
      rot[t] = std::atan2(p01 - p10, p00 + p11);
    }
  }

  VectorXd arap_rhs() const {
    VectorXd b = VectorXd::Zero(2 * N);
    for (std::size_t t = 0; t < tris.size(); ++t) {
      const double cs = std::cos(rot[t]), sn = std::sin(rot[t]);
      for (int k = 0; k < 3; ++k) {
        const int i = tris[t][k], j = tris[t][(k + 1) % 3];
        const Vec2 e = rest[i] - rest[j];
        const double rx = cs * e.x - sn * e.y, ry = sn * e.x + cs * e.y;
        const double c = cot[t][k];
        b[2 * i] += c * rx, b[2 * i + 1] += c * ry, b[2 * j] -= c * rx, b[2 * j + 1] -= c * ry;
      }
    }
    return b;
  }

  double arap_energy() const {
    double E = 0;
    for (std::size_t t = 0; t < tris.size(); ++t) {
      const double cs = std::cos(rot[t]), sn = std::sin(rot[t]);
      for (int k = 0; k < 3; ++k) {
        const int i = tris[t][k], j = tris[t][(k + 1) % 3];
        const Vec2 e = rest[i] - rest[j];
        const double dx = x[2 * i] - x[2 * j] - (cs * e.x - sn * e.y);
        const double dy = x[2 * i + 1] - x[2 * j + 1] - (sn * e.x + cs * e.y);
        E += cot[t][k] * (dx * dx + dy * dy);
      }
    }
    return E;
  }

  // E_B (eq. 4.7) at the current iterate: its targets b_k = s_k·Δ_k − cd_k
  // with Δ_k = W_k·v̂ + cd_k the current offset and s_k = L0_k/‖Δ_k‖; adds
  // w2·Wᵀb to the x and y unknowns of the boundary vertices and returns
  // Σ‖b_k‖². One fused pass over W (#pairs × #m), row by row.
  double add_distance_rhs(VectorXd& r, double w2) const {
    const Eigen::Index P = wb_mat.rows();
    if (!P) return 0;
    Eigen::VectorXd vx(m), vy(m), rx = Eigen::VectorXd::Zero(m), ry = Eigen::VectorXd::Zero(m);
    for (int i = 0; i < m; ++i) vx[i] = x[2 * i], vy[i] = x[2 * i + 1];
    double sq = 0;
    for (Eigen::Index k = 0; k < P; ++k) {
      const auto row = wb_mat_t.col(k);  // W_k as a contiguous column of Wᵀ
      const double dx = row.dot(vx) + b_cd[k].x, dy = row.dot(vy) + b_cd[k].y;
      const double len = std::hypot(dx, dy);
      const double sc = len > 1e-9 ? b_rest_len[k] / len : 1.0;
      const double tx = sc * dx - b_cd[k].x, ty = sc * dy - b_cd[k].y;
      rx.noalias() += tx * row;
      ry.noalias() += ty * row;
      sq += tx * tx + ty * ty;
    }
    for (int i = 0; i < m; ++i) r[2 * i] += w2 * rx[i], r[2 * i + 1] += w2 * ry[i];
    return sq;
  }

  // Max eq. 4.1 residual (both forms) over the cage's interactions: the E_M rows' residual.
  double interaction_residual() const {
    if (!motion.count()) return 0;
    const VectorXd res = motion.mat() * x - Eigen::Map<const VectorXd>(motion.rhs.data(), motion.count());
    double worst = 0;
    for (Eigen::Index r = 0; r + 1 < res.size(); r += 2) worst = std::max(worst, std::hypot(res[r], res[r + 1]));
    return worst;
  }

  double handle_residual() const {
    double worst = 0;
    const auto C = handles.mat();
    for (int r = 0; r + 1 < handles.count(); r += 2) {
      const double ex = C.row(r).dot(x) - handles.rhs[r], ey = C.row(r + 1).dot(x) - handles.rhs[r + 1];
      worst = std::max(worst, std::hypot(ex, ey));
    }
    const auto F = fixed.mat();
    for (int r = 0; r + 1 < fixed.count(); r += 2) {
      const double ex = F.row(r).dot(x) - fixed.rhs[r], ey = F.row(r + 1).dot(x) - fixed.rhs[r + 1];
      worst = std::max(worst, std::hypot(ex, ey));
    }
    return worst;
  }
};

SpatialEditor::SpatialEditor() : impl_(std::make_unique<Impl>()) {}
SpatialEditor::~SpatialEditor() = default;
SpatialEditor::SpatialEditor(SpatialEditor&&) noexcept = default;
SpatialEditor& SpatialEditor::operator=(SpatialEditor&&) noexcept = default;

bool SpatialEditor::active() const { return impl_->active; }
const std::vector<Vec2>& SpatialEditor::deformed() const { return impl_->verts; }
std::vector<Vec2> SpatialEditor::deformed_boundary() const {
  std::vector<Vec2> out(static_cast<std::size_t>(impl_->m));
  for (int i = 0; i < impl_->m; ++i) out[i] = {impl_->x[2 * i], impl_->x[2 * i + 1]};
  return out;
}

void SpatialEditor::begin(const Scene& scene, const CageMesh& mesh, const CageBinding& binding,
                          const std::vector<SpatialHandle>& hs, const SpatialOptions& o,
                          const std::vector<Vec2>& start) {
  if (binding.domain != CageDomain::space) throw base::Error("spatial editor: the cage is a time cage");
  if (mesh.boundary_count != binding.boundary_count())
    throw base::Error("spatial editor: the mesh and the binding have different boundaries");
  for (int i = 0; i < mesh.boundary_count; ++i)
    if (!(mesh.vertices[i] == binding.rest[i]))
      throw base::Error("spatial editor: the mesh and the binding have different boundaries");
  if (hs.empty()) throw base::Error("spatial editor: no handle (drag or pin a cage vertex or an enclosed point)");
  if (!start.empty() && start.size() != mesh.vertices.size())
    throw base::Error("spatial editor: start has " + std::to_string(start.size()) + " vertices, the mesh " +
                      std::to_string(mesh.vertices.size()));
  for (std::size_t h = 0; h < hs.size(); ++h) {
    const SpatialHandle& s = hs[h];
    if (!std::isfinite(s.target.x) || !std::isfinite(s.target.y))
      throw base::Error("spatial editor: handle " + std::to_string(h) + " has a non-finite target");
    if (s.kind == SpatialHandle::Kind::cage_vertex) {
      if (s.vertex < 0 || s.vertex >= mesh.boundary_count)
        throw base::Error("spatial editor: handle " + std::to_string(h) + " names cage vertex " +
                          std::to_string(s.vertex) + ", the cage has " + std::to_string(mesh.boundary_count));
    } else {
      if (s.point.character < 0 || s.point.character >= static_cast<int>(scene.characters.size()) ||
          s.point.index < 0 || s.point.index >= static_cast<int>(scene.characters[s.point.character].path.size()) ||
          binding.row(s.point) < 0)
        throw base::Error("spatial editor: handle " + std::to_string(h) + " is on path point (" +
                          std::to_string(s.point.character) + ", " + std::to_string(s.point.index) +
                          "), which the cage does not enclose");
    }
  }

  Impl fresh;
  Impl& d = fresh;
  d.opt = o;
  d.m = mesh.boundary_count;
  d.N = static_cast<int>(mesh.vertices.size());
  d.rest = mesh.vertices;
  d.tris = mesh.triangles;
  d.edges = mesh.edges;
  const int n = 2 * d.N;
  d.x.resize(n);
  for (int i = 0; i < d.N; ++i) {
    const Vec2 p = start.empty() ? mesh.vertices[i] : start[i];
    d.x[2 * i] = p.x, d.x[2 * i + 1] = p.y;
  }

  // Cotangent weights (eq. 4.6): edge (k, k+1) of a triangle weighs the
  // cotangent of the angle at the third vertex; clamped positive so the
  // energy stays convex for obtuse triangles.
  d.lap = MatrixXd::Zero(n, n);
  d.cot.resize(d.tris.size());
  for (std::size_t t = 0; t < d.tris.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      const int i = d.tris[t][k], j = d.tris[t][(k + 1) % 3], o3 = d.tris[t][(k + 2) % 3];
      const Vec2 a = d.rest[i] - d.rest[o3], b = d.rest[j] - d.rest[o3];
      const double c = std::clamp(dot(a, b) / std::max(std::abs(cross(a, b)), 1e-300), 1e-3, 1e3);
      d.cot[t][k] = c;
      for (int q = 0; q < 2; ++q) {
        d.lap(2 * i + q, 2 * i + q) += c, d.lap(2 * j + q, 2 * j + q) += c;
        d.lap(2 * i + q, 2 * j + q) -= c, d.lap(2 * j + q, 2 * i + q) -= c;
      }
    }

  // E_C: handles.
  d.handles.cols = d.fixed.cols = d.motion.cols = n;
  std::vector<std::vector<double>> wb_rows;
  for (const SpatialHandle& s : hs) {
    d.handle_pinned.push_back(s.pinned ? 1 : 0);
    if (s.kind == SpatialHandle::Kind::cage_vertex) {
      d.handle_expr.push_back({});
      d.handle_vertex.push_back(s.vertex);
      d.handles.add(s.target.x)[2 * s.vertex] = 1;
      d.handles.add(s.target.y)[2 * s.vertex + 1] = 1;
    } else {
      PointExpr e = expr_of(scene, binding, s.point);
      double* rx = d.handles.add(s.target.x - e.c.x);
      double* ry = d.handles.add(s.target.y - e.c.y);
      rx = d.handles.a.data() + d.handles.a.size() - 2 * static_cast<std::size_t>(n);
      ry = rx + n;
      add_expr(rx, ry, e, 1.0);
      d.handle_expr.push_back(std::move(e));
      d.handle_vertex.push_back(-1);
    }
  }

  // Interactions: inside → E_M and E_B; partner outside → fix the inside
  // point and its neighbours.
  std::vector<char> fixed_done(binding.points.size(), 0);
  const auto fix = [&](PointRef p) {
    const int nk = static_cast<int>(scene.characters[p.character].path.size());
    for (int k = std::max(0, p.index - 1); k <= std::min(nk - 1, p.index + 1); ++k) {
      const int r = binding.row({p.character, k});
      if (r < 0 || fixed_done[r]) continue;
      fixed_done[r] = 1;
      const PointExpr e = expr_of(scene, binding, {p.character, k});
      const Vec2 target = scene.characters[p.character].path[k];
      d.fixed.add(target.x - e.c.x);
      d.fixed.add(target.y - e.c.y);
      double* rx = d.fixed.a.data() + d.fixed.a.size() - 2 * static_cast<std::size_t>(n);
      add_expr(rx, rx + n, e, 1.0);
      ++d.fixed_points;
    }
  };
  for (const SpatialInteraction& si : scene.spatial) {
    const PointRef a{si.a, si.i}, b{si.b, si.j};
    const bool ina = binding.row(a) >= 0, inb = binding.row(b) >= 0;
    if (!ina && !inb) continue;
    if (ina != inb) {
      fix(ina ? a : b);
      continue;
    }
    const int na = static_cast<int>(scene.characters[si.a].path.size());
    const int nb = static_cast<int>(scene.characters[si.b].path.size());
    struct {
      PointExpr pa, pb, blo, bhi, alo, ahi;
      double cx, cy, dx, dy;
    } it{expr_of(scene, binding, a),
         expr_of(scene, binding, b),
         expr_of(scene, binding, {si.b, tangent_lo(si.j)}),
         expr_of(scene, binding, {si.b, tangent_hi(si.j, nb)}),
         expr_of(scene, binding, {si.a, tangent_lo(si.i)}),
         expr_of(scene, binding, {si.a, tangent_hi(si.i, na)}),
         si.cx,
         si.cy,
         si.dx,
         si.dy};
    // p̂a − p̂b − cx·tb − cy·R90·tb = 0, tb = p̂b_hi − p̂b_lo; and the d form.
    for (int form = 0; form < 2; ++form) {
      const PointExpr& p = form == 0 ? it.pa : it.pb;
      const PointExpr& q = form == 0 ? it.pb : it.pa;
      const PointExpr& hi = form == 0 ? it.bhi : it.ahi;
      const PointExpr& lo = form == 0 ? it.blo : it.alo;
      const double cx = form == 0 ? it.cx : it.dx, cy = form == 0 ? it.cy : it.dy;
      const Vec2 t0 = hi.c - lo.c;
      const Vec2 k = p.c - q.c - cx * t0 - cy * rot90(t0);
      d.motion.add(-k.x);
      d.motion.add(-k.y);
      double* rx = d.motion.a.data() + d.motion.a.size() - 2 * static_cast<std::size_t>(n);
      double* ry = rx + n;
      add_expr(rx, ry, p, 1), add_expr(rx, ry, q, -1);
      add_expr(rx, ry, hi, -cx), add_expr(rx, ry, lo, cx);
      add_expr_rot(rx, ry, hi, -cy), add_expr_rot(rx, ry, lo, cy);
    }
    // E_B: p̂a − p̂b = s·(p̄a − p̄b).
    std::vector<double> w(static_cast<std::size_t>(d.m));
    for (int i = 0; i < d.m; ++i) w[i] = it.pa.w[i] - it.pb.w[i];
    wb_rows.push_back(std::move(w));
    d.b_cd.push_back(it.pa.c - it.pb.c);
    d.b_rest_len.push_back(norm(scene.characters[si.a].path[si.i] - scene.characters[si.b].path[si.j]));
    ++d.n_inter;
  }

  // Normal matrices; a tiny pull towards the previous iterate keeps them
  // positive definite whatever the constraint set.
  const double wc2 = o.wc * o.wc, wm2 = o.wm * o.wm, wb2 = o.wb * o.wb;
  MatrixXd A = d.lap;
  if (d.handles.count()) A.noalias() += wc2 * d.handles.mat().transpose() * d.handles.mat();
  if (d.fixed.count()) A.noalias() += wc2 * d.fixed.mat().transpose() * d.fixed.mat();
  if (d.motion.count()) A.noalias() += wm2 * d.motion.mat().transpose() * d.motion.mat();
  d.eps = 1e-9 * std::max(1.0, A.diagonal().maxCoeff());
  A.diagonal().array() += d.eps;
  d.first.compute(A);
  d.wb_mat.resize(static_cast<Eigen::Index>(wb_rows.size()), d.m);
  for (std::size_t k = 0; k < wb_rows.size(); ++k)
    for (int i = 0; i < d.m; ++i) d.wb_mat(static_cast<Eigen::Index>(k), i) = wb_rows[k][i];
  d.wb_mat_t = d.wb_mat.transpose();
  if (d.wb_mat.rows()) {
    const MatrixXd G = d.wb_mat.transpose() * d.wb_mat;
    for (int i = 0; i < d.m; ++i)
      for (int j = 0; j < d.m; ++j) A(2 * i, 2 * j) += wb2 * G(i, j), A(2 * i + 1, 2 * j + 1) += wb2 * G(i, j);
  }
  d.rhs_fixed = VectorXd::Zero(n);
  {
    const auto vec = [](const Rows& r) { return Eigen::Map<const VectorXd>(r.rhs.data(), r.count()); };
    if (d.fixed.count()) d.rhs_fixed.noalias() += wc2 * d.fixed.mat().transpose() * vec(d.fixed);
    if (d.motion.count()) d.rhs_fixed.noalias() += wm2 * d.motion.mat().transpose() * vec(d.motion);
  }
  d.later.compute(A);
  d.a_later = std::move(A);
  if (d.first.info() != Eigen::Success || d.later.info() != Eigen::Success)
    throw base::Error("spatial editor: the system could not be factorized");
  d.active = true;
  d.local_step();
  d.sync();
  *impl_ = std::move(fresh);
}

SpatialSolveStats SpatialEditor::solve(const std::vector<Vec2>& targets) {
  Impl& d = *impl_;
  if (!d.active) throw base::Error("spatial editor: solve() before begin()");
  if (targets.size() != d.handle_expr.size())
    throw base::Error("spatial editor: " + std::to_string(targets.size()) + " targets for " +
                      std::to_string(d.handle_expr.size()) + " handles");
  for (std::size_t h = 0; h < targets.size(); ++h)
    if (!std::isfinite(targets[h].x) || !std::isfinite(targets[h].y))
      throw base::Error("spatial editor: target " + std::to_string(h) + " is not finite");
  for (std::size_t h = 0; h < targets.size(); ++h) {
    const Vec2 c = d.handle_expr[h].c;
    d.handles.rhs[2 * h] = targets[h].x - c.x;
    d.handles.rhs[2 * h + 1] = targets[h].y - c.y;
  }
  const double wc2 = d.opt.wc * d.opt.wc, wb2 = d.opt.wb * d.opt.wb;
  d.rhs_const = d.rhs_fixed;
  const auto vec = [](const Rows& r) { return Eigen::Map<const VectorXd>(r.rhs.data(), r.count()); };
  if (d.handles.count()) d.rhs_const.noalias() += wc2 * d.handles.mat().transpose() * vec(d.handles);
  // E_B's targets (eq. 4.7) come from the paths as they are when this
  // update starts (p̄ = the previous update's result) and are held over its
  // iterations: one pass over the interactions per mouse move instead of
  // one per iteration. The very first iteration of a drag runs without E_B.
  VectorXd distance_rhs;
  for (int it = 0; it < std::max(1, d.opt.iterations); ++it) {
    d.local_step();
    VectorXd b = d.arap_rhs() + d.rhs_const + d.eps * d.x;
    if (d.iteration == 0) {
      d.x = d.first.solve(b);
    } else {
      if (distance_rhs.size() == 0) {
        distance_rhs = VectorXd::Zero(2 * d.N);
        d.add_distance_rhs(distance_rhs, wb2);
      }
      d.x = d.later.solve(b + distance_rhs);
    }
    ++d.iteration;
  }
  d.local_step();
  d.sync();
  SpatialSolveStats s;
  if (d.opt.measure) {
    s.energy_arap = d.arap_energy();
    s.handle_residual_m = d.handle_residual();
    if (d.opt.measure_interactions) s.interaction_residual_m = d.interaction_residual();
  }
  s.interactions = d.n_inter;
  s.fixed_points = d.fixed_points;
  return s;
}

SnapbackProblem SpatialEditor::snapback_problem() const {
  const Impl& d = *impl_;
  if (!d.active) throw base::Error("spatial editor: no drag to snap back");
  const int n = 2 * d.N;
  const double wc2 = d.opt.wc * d.opt.wc, ws2 = d.opt.snapback_handle_weight * d.opt.snapback_handle_weight;
  const double wm2 = d.opt.wm * d.opt.wm, wb2 = d.opt.wb * d.opt.wb;
  const auto vec = [](const Rows& r) { return Eigen::Map<const VectorXd>(r.rhs.data(), r.count()); };
  // f(x) = E_D(x; R fixed) + ws²‖Hx − h‖² + wc²‖Fx − f‖² + wm²‖Mx − m‖²
  //        + wb²‖Bx − b(x_now)‖² + ε‖x − x_now‖² = xᵀSx − 2rᵀx + f(0).
  // The dragged handles' rows at the lowered weight ws (pins keep w_c).
  Rows dragged, pinned;
  dragged.cols = pinned.cols = n;
  for (std::size_t h = 0; h < d.handle_pinned.size(); ++h) {
    Rows& to = d.handle_pinned[h] ? pinned : dragged;
    for (int q = 0; q < 2; ++q) {
      const int row = static_cast<int>(2 * h) + q;
      double* r = to.add(d.handles.rhs[row]);
      std::copy(d.handles.a.begin() + static_cast<std::ptrdiff_t>(row) * n,
                d.handles.a.begin() + static_cast<std::ptrdiff_t>(row + 1) * n, r);
    }
  }
  MatrixXd S = d.a_later;
  if (dragged.count()) S.noalias() -= (wc2 - ws2) * dragged.mat().transpose() * dragged.mat();
  VectorXd r = d.arap_rhs() + d.eps * d.x;
  double c0 = d.eps * d.x.squaredNorm();
  for (std::size_t t = 0; t < d.tris.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      const Vec2 e = d.rest[d.tris[t][k]] - d.rest[d.tris[t][(k + 1) % 3]];
      c0 += d.cot[t][k] * dot(e, e);
    }
  const auto term = [&](const Rows& rows, const VectorXd& rhs, double w2) {
    if (!rows.count()) return;
    r.noalias() += w2 * rows.mat().transpose() * rhs;
    c0 += w2 * rhs.squaredNorm();
  };
  term(dragged, vec(dragged), ws2);
  term(pinned, vec(pinned), wc2);
  term(d.fixed, vec(d.fixed), wc2);
  term(d.motion, vec(d.motion), wm2);
  c0 += wb2 * d.add_distance_rhs(r, wb2);
  SnapbackProblem p;
  p.n = n;
  p.S0.resize(static_cast<std::size_t>(n) * n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) p.S0[static_cast<std::size_t>(i) * n + j] = 0.5 * (S(i, j) + S(j, i));
  p.s0.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) p.s0[i] = -2 * r[i];
  p.c0 = c0;
  p.edges = d.edges;
  for (const auto& [i, j] : d.edges) {
    const double l2 = dot(d.rest[j] - d.rest[i], d.rest[j] - d.rest[i]);
    p.lo.push_back(d.opt.tau_min * d.opt.tau_min * l2);
    p.hi.push_back(d.opt.tau_max * d.opt.tau_max * l2);
  }
  return p;
}

SnapbackStats SpatialEditor::release() {
  Impl& d = *impl_;
  if (!d.active) throw base::Error("spatial editor: release() without a drag");
  SnapbackStats st;
  st.min_ratio_before = 1e300, st.max_ratio_before = 0;
  for (const auto& [i, j] : d.edges) {
    const double r = norm(d.verts[j] - d.verts[i]) / norm(d.rest[j] - d.rest[i]);
    st.min_ratio_before = std::min(st.min_ratio_before, r);
    st.max_ratio_before = std::max(st.max_ratio_before, r);
    if (r < d.opt.tau_min || r > d.opt.tau_max) ++st.violated_edges;
  }
  st.min_ratio_after = st.min_ratio_before, st.max_ratio_after = st.max_ratio_before;
  if (st.violated_edges > 0) {
    st.needed = true;
    const SnapbackProblem p = snapback_problem();
    std::vector<double> x0(d.x.data(), d.x.data() + d.x.size());
    std::vector<double> x;
    st.algorithm = d.opt.snapback_algorithm;
    if (st.algorithm == SnapbackAlgorithm::sdp) {
      SnapbackSdpSolution sol = solve_snapback_sdp(p, x0);
      x = std::move(sol.x);
      st.objective = sol.objective;
      st.lower_bound = sol.lower_bound;
    } else {
      SnapbackSolution sol = solve_snapback(p, x0);
      x = std::move(sol.x);
      st.iterations = sol.iterations;
      st.objective = sol.objective;
    }
    d.x = Eigen::Map<const VectorXd>(x.data(), static_cast<Eigen::Index>(x.size()));
    d.sync();
    st.min_ratio_after = 1e300, st.max_ratio_after = 0;
    for (const auto& [i, j] : d.edges) {
      const double r = norm(d.verts[j] - d.verts[i]) / norm(d.rest[j] - d.rest[i]);
      st.min_ratio_after = std::min(st.min_ratio_after, r);
      st.max_ratio_after = std::max(st.max_ratio_after, r);
    }
  }
  d.active = false;
  return st;
}

}  // namespace troupe::crowd
