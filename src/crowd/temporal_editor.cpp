#include "crowd/temporal_editor.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "crowd/dense_qp.h"
#include "crowd/mvc.h"

namespace troupe::crowd {
namespace {

// A time-track point as an affine function of the boundary times:
// t̂ = c + Σ_i w_i û_i (#m weights; none for a point outside the cage).
struct TimeExpr {
  std::vector<double> w;
  double c = 0;
  double eval(const std::vector<double>& u) const {
    double t = c;
    for (std::size_t i = 0; i < w.size(); ++i) t += w[i] * u[i];
    return t;
  }
};

TimeExpr expr_of(const Scene& scene, const CageBinding& b, PointRef p) {
  TimeExpr e;
  const int r = b.row(p);
  if (r < 0) {
    e.c = scene.characters[p.character].time[p.index];
    return e;
  }
  const int m = b.boundary_count();
  const float* w = b.weights_of(r);
  e.w.assign(w, w + m);
  e.c = b.base[r].x;
  for (int i = 0; i < m; ++i) e.c -= e.w[i] * b.rest[i].x;
  return e;
}

// Two consecutive points (lo, hi) of a time track, at least one enclosed:
// t̂_hi − t̂_lo must stay ≥ min_step. Rows index the binding (−1 = outside,
// time constant).
struct TrackStep {
  int lo_row = -1, hi_row = -1;
  double lo_t = 0, hi_t = 0;  // rest times (bind time; the scene's for outside points)
  double min_step = 0;        // seconds
};

struct Sync {
  TimeExpr a, b;
  double g = 0;
};

bool valid_point(const Scene& s, PointRef p) {
  return p.character >= 0 && p.character < static_cast<int>(s.characters.size()) && p.index >= 0 &&
         p.index < static_cast<int>(s.characters[p.character].time.size());
}

void check_options(const TemporalOptions& o) {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  if (!positive(o.wc) || !positive(o.wm) || !positive(o.snapback_handle_weight))
    throw base::Error("temporal editor: weights must be positive and finite");
  if (!(positive(o.ratio_min) && o.ratio_min <= 1 && std::isfinite(o.ratio_max) && o.ratio_max >= 1))
    throw base::Error("temporal editor: ratio bounds must satisfy 0 < ratio_min ≤ 1 ≤ ratio_max, got " +
                      std::to_string(o.ratio_min) + " and " + std::to_string(o.ratio_max));
  if (!(positive(o.track_min_ratio) && o.track_min_ratio <= 1))
    throw base::Error("temporal editor: track_min_ratio must be in (0, 1], got " + std::to_string(o.track_min_ratio));
  if (!std::isfinite(o.flat_edge_s)) throw base::Error("temporal editor: flat_edge_s must be finite");
}

}  // namespace

struct TemporalEditor::Impl {
  TemporalOptions opt;
  const CageBinding* binding = nullptr;  // for the track shifts (weights, base)
  int m = 0;
  std::vector<double> u;              // #m rest times
  std::vector<double> row_y;          // #m rest rows
  std::vector<double> interior_mvc;   // (#N − #m) × #m
  std::vector<TimeExpr> handle_expr;  // per handle
  std::vector<double> handle_target;  // per handle, seconds
  std::vector<Sync> syncs;
  std::vector<TrackStep> steps;
  std::vector<char> step_added;
  std::vector<std::pair<int, int>> bounded;  // boundary edges (i, i+1) with ratio rows
  std::vector<double> Q;                     // #m × #m normal matrix of the drag (without ε)
  double eps = 0;
  DenseQP qp;
  QPConstraints cons;  // ratio rows, then track rows
  int ratio_rows = 0;
  std::vector<double> x;      // #m current û
  std::vector<double> shift;  // #E time shifts of the enclosed points at the last QP solution
  std::vector<float> du;      // #m û − u (scratch)
  TemporalSolveStats last;
  bool active = false;

  // shift (#E) = Σ_i γμ_i (û_i − u_i) for every enclosed point, in float
  // like CageDeformJob (the hot loop reads #E × #m floats), rows split
  // over the cores. No allocation once `shift` and `du` have their size.
  void shifts_of(const std::vector<double>& uh) {
    const long long rows = binding->enclosed();
    shift.resize(static_cast<std::size_t>(rows));
    du.resize(static_cast<std::size_t>(m));
    for (int i = 0; i < m; ++i) du[i] = static_cast<float>(uh[i] - u[i]);
    const float* w = binding->weights.data();
    const float* dv = du.data();
    double* out = shift.data();
    const int mm = m;
#pragma omp parallel for schedule(static) if (rows > 4096)
    for (long long r = 0; r < rows; ++r) {
      const float* row = w + r * mm;
      float sx = 0;
      for (int i = 0; i < mm; ++i) sx += row[i] * dv[i];
      out[r] = sx;
    }
  }
  double step_time(const TrackStep& s, bool hi) const {
    const int r = hi ? s.hi_row : s.lo_row;
    return (hi ? s.hi_t : s.lo_t) + (r >= 0 ? shift[r] : 0.0);
  }

  // The linear term of ½ûᵀ(2Q′)û − 2bᵀû with the handles at weight w_h:
  // b = Hᵀh + w_h² Σ handle rows + w_m² Σ sync rows + ε û_prev.
  std::vector<double> linear_term(double wh) const {
    std::vector<double> b(static_cast<std::size_t>(m), 0.0);
    for (int i = 0; i < m; ++i) {
      const int j = (i + 1) % m;
      const double h = u[j] - u[i];
      b[j] += h, b[i] -= h;
    }
    const double wh2 = wh * wh, wm2 = opt.wm * opt.wm;
    for (std::size_t k = 0; k < handle_expr.size(); ++k) {
      const double f = handle_target[k] - handle_expr[k].c;
      for (int i = 0; i < m; ++i) b[i] += wh2 * handle_expr[k].w[i] * f;
    }
    for (const Sync& s : syncs) {
      const double f = s.g - (s.a.c - s.b.c);
      for (int i = 0; i < m; ++i) b[i] += wm2 * ((s.a.w.empty() ? 0 : s.a.w[i]) - (s.b.w.empty() ? 0 : s.b.w[i])) * f;
    }
    for (int i = 0; i < m; ++i) b[i] = -(b[i] + eps * x[i]);
    return b;
  }

  void add_step_row(std::size_t k) {
    const TrackStep& s = steps[k];
    std::vector<double> w(static_cast<std::size_t>(m), 0.0);
    if (s.hi_row >= 0)
      for (int i = 0; i < m; ++i) w[i] += binding->weights_of(s.hi_row)[i];
    if (s.lo_row >= 0)
      for (int i = 0; i < m; ++i) w[i] -= binding->weights_of(s.lo_row)[i];
    double wu = 0;
    for (int i = 0; i < m; ++i) wu += w[i] * u[i];
    double* row = cons.add_ge(s.min_step - (s.hi_t - s.lo_t) + wu);
    std::copy(w.begin(), w.end(), row);
    step_added[k] = 1;
  }

  // The QP for the current targets with the handles at weight wh, adding
  // track-step rows until every enclosed track keeps its minimum steps.
  // Returns û and the active rows. `cons` keeps the added rows for later
  // solves: the QP is strictly convex, so an optimum that meets every step
  // is the optimum with all step rows, whichever were added.
  QPResult run(double wh) {
    const std::vector<double> g = linear_term(wh);
    for (int round = 0; round < 200; ++round) {
      QPResult res;
      try {
        res = qp.solve(g, cons);
      } catch (const base::Error&) {
        // Synchronisations that contradict each other or the monotone
        // bounds: keep them as the soft E_M′ only.
        if (cons.eq_count() == 0) throw;
        cons.eq.clear(), cons.eq_rhs.clear();
        continue;
      }
      shifts_of(res.x);
      std::vector<std::pair<double, std::size_t>> violated;
      for (std::size_t k = 0; k < steps.size(); ++k) {
        const double d = step_time(steps[k], true) - step_time(steps[k], false);
        if (step_added[k]) {
          if (!(d > 0)) throw base::Error("temporal editor: could not keep the time tracks increasing");
        } else if (d < steps[k].min_step * (1 - 1e-9) - 1e-12) {
          violated.emplace_back(d - steps[k].min_step, k);
        }
      }
      if (violated.empty()) return res;
      std::sort(violated.begin(), violated.end());
      for (std::size_t v = 0; v < std::min<std::size_t>(violated.size(), 64); ++v) add_step_row(violated[v].second);
    }
    throw base::Error("temporal editor: could not keep the time tracks increasing");
  }

  TemporalSolveStats stats(const QPResult& res) const {
    TemporalSolveStats st;
    for (int i = 0; i < m; ++i) {
      const int j = (i + 1) % m;
      const double e = (x[j] - x[i]) - (u[j] - u[i]);
      st.energy += e * e;
    }
    for (std::size_t k = 0; k < handle_expr.size(); ++k)
      st.handle_residual_s = std::max(st.handle_residual_s, std::abs(handle_expr[k].eval(x) - handle_target[k]));
    for (const Sync& s : syncs)
      st.sync_residual_s = std::max(st.sync_residual_s, std::abs(s.a.eval(x) - s.b.eval(x) - s.g));
    st.interactions = static_cast<int>(syncs.size());
    st.exact_sync = cons.eq_count() > 0;
    st.active_constraints = static_cast<int>(res.active.size());
    st.ratio_rows = ratio_rows;
    st.track_rows = cons.ge_count() - ratio_rows;
    if (!bounded.empty()) st.min_ratio = 1e300, st.max_ratio = -1e300;
    for (const auto& [i, j] : bounded) {
      const double r = (x[j] - x[i]) / (u[j] - u[i]);
      st.min_ratio = std::min(st.min_ratio, r), st.max_ratio = std::max(st.max_ratio, r);
    }
    for (const TrackStep& s : steps) {
      const double rest = s.hi_t - s.lo_t;
      if (rest > 0)
        st.min_track_ratio = std::min(st.min_track_ratio, (step_time(s, true) - step_time(s, false)) / rest);
    }
    return st;
  }

  // Factorizes Q + (w_h² − w_c²)·Σ handle rows + εI.
  void factorize(double wh) {
    std::vector<double> A = Q;
    const double dw = wh * wh - opt.wc * opt.wc;
    if (dw != 0)
      for (const TimeExpr& e : handle_expr)
        for (int i = 0; i < m; ++i)
          for (int j = 0; j < m; ++j) A[static_cast<std::size_t>(i) * m + j] += dw * e.w[i] * e.w[j];
    for (int i = 0; i < m; ++i) A[static_cast<std::size_t>(i) * m + i] += eps;
    qp.factorize(m, A);
  }
};

TemporalEditor::TemporalEditor() : impl_(std::make_unique<Impl>()) {}
TemporalEditor::~TemporalEditor() = default;
TemporalEditor::TemporalEditor(TemporalEditor&&) noexcept = default;
TemporalEditor& TemporalEditor::operator=(TemporalEditor&&) noexcept = default;

bool TemporalEditor::active() const { return impl_->active; }
const std::vector<double>& TemporalEditor::times() const { return impl_->x; }

std::vector<Vec2> TemporalEditor::deformed_boundary() const {
  const Impl& d = *impl_;
  std::vector<Vec2> out(static_cast<std::size_t>(d.m));
  for (int i = 0; i < d.m; ++i) out[i] = {d.x[i], d.row_y[i]};
  return out;
}

std::vector<Vec2> TemporalEditor::deformed() const {
  const Impl& d = *impl_;
  std::vector<Vec2> out = deformed_boundary();
  const std::size_t interior = d.m > 0 ? d.interior_mvc.size() / static_cast<std::size_t>(d.m) : 0;
  for (std::size_t k = 0; k < interior; ++k) {
    const double* lam = d.interior_mvc.data() + k * d.m;
    Vec2 p{0, 0};
    for (int i = 0; i < d.m; ++i) p.x += lam[i] * d.x[i], p.y += lam[i] * d.row_y[i];
    out.push_back(p);
  }
  return out;
}

std::vector<Vec2> TemporalEditor::displacements() const {
  const Impl& d = *impl_;
  std::vector<Vec2> out(d.shift.size());
  for (std::size_t r = 0; r < d.shift.size(); ++r) out[r] = {d.shift[r], 0};
  return out;
}

void TemporalEditor::begin(const Scene& scene, const CageMesh& mesh, const CageBinding& binding,
                           const std::vector<TemporalHandle>& hs, const TemporalOptions& o,
                           const std::vector<double>& start) {
  if (binding.domain != CageDomain::time) throw base::Error("temporal editor: the cage is a space cage");
  if (mesh.boundary_count != binding.boundary_count())
    throw base::Error("temporal editor: the mesh and the binding have different boundaries");
  for (int i = 0; i < mesh.boundary_count; ++i)
    if (!(mesh.vertices[i] == binding.rest[i]))
      throw base::Error("temporal editor: the mesh and the binding have different boundaries");
  if (binding.char_offset.size() != scene.characters.size() + 1)
    throw base::Error("temporal editor: the binding was made for another scene");
  check_options(o);
  if (hs.empty()) throw base::Error("temporal editor: no handle (drag or pin a cage vertex or an enclosed point)");
  const int m = mesh.boundary_count;
  if (!start.empty() && start.size() != static_cast<std::size_t>(m))
    throw base::Error("temporal editor: start has " + std::to_string(start.size()) + " times, the cage " +
                      std::to_string(m) + " vertices");
  for (std::size_t i = 0; i < start.size(); ++i)
    if (!std::isfinite(start[i]))
      throw base::Error("temporal editor: start time " + std::to_string(i) + " is not finite");
  for (std::size_t h = 0; h < hs.size(); ++h) {
    const TemporalHandle& s = hs[h];
    if (!std::isfinite(s.target))
      throw base::Error("temporal editor: handle " + std::to_string(h) + " has a non-finite target");
    if (s.kind == TemporalHandle::Kind::cage_vertex) {
      if (s.vertex < 0 || s.vertex >= m)
        throw base::Error("temporal editor: handle " + std::to_string(h) + " names cage vertex " +
                          std::to_string(s.vertex) + ", the cage has " + std::to_string(m));
    } else if (!valid_point(scene, s.point) || binding.row(s.point) < 0) {
      throw base::Error("temporal editor: handle " + std::to_string(h) + " is on track point (" +
                        std::to_string(s.point.character) + ", " + std::to_string(s.point.index) +
                        "), which the cage does not enclose");
    }
  }
  for (std::size_t k = 0; k < scene.temporal.size(); ++k) {
    const TemporalInteraction& ti = scene.temporal[k];
    if (!valid_point(scene, {ti.a, ti.i}) || !valid_point(scene, {ti.b, ti.j}) || !std::isfinite(ti.g))
      throw base::Error("temporal editor: temporal interaction " + std::to_string(k) + " is not valid");
  }

  Impl fresh;
  Impl& d = fresh;
  d.opt = o;
  d.binding = &binding;
  d.m = m;
  for (int i = 0; i < m; ++i) d.u.push_back(binding.rest[i].x), d.row_y.push_back(binding.rest[i].y);
  d.x = start.empty() ? d.u : start;
  std::vector<double> lam(static_cast<std::size_t>(m));
  for (std::size_t k = static_cast<std::size_t>(m); k < mesh.vertices.size(); ++k) {
    mean_value_coordinates(binding.rest.data(), m, mesh.vertices[k], lam.data());
    d.interior_mvc.insert(d.interior_mvc.end(), lam.begin(), lam.end());
  }

  // E_D′: the ring of boundary differences, HᵀH.
  d.Q.assign(static_cast<std::size_t>(m) * m, 0.0);
  const auto at = [&](int i, int j) -> double& { return d.Q[static_cast<std::size_t>(i) * m + j]; };
  for (int i = 0; i < m; ++i) {
    const int j = (i + 1) % m;
    at(i, i) += 1, at(j, j) += 1, at(i, j) -= 1, at(j, i) -= 1;
  }
  // E_C′: handles.
  const double wc2 = o.wc * o.wc, wm2 = o.wm * o.wm;
  for (const TemporalHandle& s : hs) {
    TimeExpr e;
    if (s.kind == TemporalHandle::Kind::cage_vertex) {
      e.w.assign(static_cast<std::size_t>(m), 0.0);
      e.w[s.vertex] = 1;
    } else {
      e = expr_of(scene, binding, s.point);
    }
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < m; ++j) at(i, j) += wc2 * e.w[i] * e.w[j];
    d.handle_expr.push_back(std::move(e));
    d.handle_target.push_back(s.target);
  }
  // E_M′: synchronisations touching the cage.
  for (const TemporalInteraction& ti : scene.temporal) {
    const PointRef a{ti.a, ti.i}, b{ti.b, ti.j};
    if (binding.row(a) < 0 && binding.row(b) < 0) continue;
    Sync s{expr_of(scene, binding, a), expr_of(scene, binding, b), ti.g};
    std::vector<double> w(static_cast<std::size_t>(m), 0.0);
    for (int i = 0; i < m; ++i) w[i] = (s.a.w.empty() ? 0 : s.a.w[i]) - (s.b.w.empty() ? 0 : s.b.w[i]);
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < m; ++j) at(i, j) += wm2 * w[i] * w[j];
    // Exact synchronisation: the same row as an equality of the QP (rows
    // the cage cannot change are left to E_M′).
    if (o.exact_sync &&
        *std::max_element(w.begin(), w.end(), [](double p, double q) { return std::abs(p) < std::abs(q); }) != 0) {
      d.cons.n = m;
      double* row = d.cons.add_eq(s.g - (s.a.c - s.b.c));
      std::copy(w.begin(), w.end(), row);
    }
    d.syncs.push_back(std::move(s));
  }
  double maxdiag = 1;
  for (int i = 0; i < m; ++i) maxdiag = std::max(maxdiag, at(i, i));
  d.eps = 1e-9 * maxdiag;

  // Eq. 4.11: ratio bounds on the boundary edges that span time.
  const double flat = o.flat_edge_s >= 0 ? o.flat_edge_s : 1.0 / scene.fps;
  d.cons.n = m;
  for (int i = 0; i < m; ++i) {
    const int j = (i + 1) % m;
    const double du = d.u[j] - d.u[i];
    if (!(std::abs(du) > flat)) continue;
    const double lo = std::min(o.ratio_min * du, o.ratio_max * du), hi = std::max(o.ratio_min * du, o.ratio_max * du);
    double* r1 = d.cons.add_ge(lo);
    r1[j] = 1, r1[i] = -1;
    double* r2 = d.cons.add_ge(-hi);
    r2[j] = -1, r2[i] = 1;
    d.bounded.emplace_back(i, j);
  }
  d.ratio_rows = d.cons.ge_count();

  // The steps of the enclosed tracks (each pair with an enclosed point).
  for (std::size_t c = 0; c < scene.characters.size(); ++c) {
    const Character& ch = scene.characters[c];
    const int n = static_cast<int>(ch.time.size());
    const auto rest_t = [&](int k, int row) { return row >= 0 ? binding.base[row].x : ch.time[k]; };
    for (int k = 0; k + 1 < n; ++k) {
      const int lo = binding.row({static_cast<int>(c), k}), hi = binding.row({static_cast<int>(c), k + 1});
      if (lo < 0 && hi < 0) continue;
      TrackStep s{lo, hi, rest_t(k, lo), rest_t(k + 1, hi), 0};
      s.min_step = o.track_min_ratio * (s.hi_t - s.lo_t);
      d.steps.push_back(s);
    }
  }
  d.step_added.assign(d.steps.size(), 0);
  d.factorize(o.wc);
  d.shifts_of(d.x);
  d.active = true;
  *impl_ = std::move(fresh);
}

TemporalSolveStats TemporalEditor::solve(const std::vector<double>& targets) {
  Impl& d = *impl_;
  if (!d.active) throw base::Error("temporal editor: solve() before begin()");
  if (targets.size() != d.handle_expr.size())
    throw base::Error("temporal editor: " + std::to_string(targets.size()) + " targets for " +
                      std::to_string(d.handle_expr.size()) + " handles");
  for (std::size_t h = 0; h < targets.size(); ++h)
    if (!std::isfinite(targets[h]))
      throw base::Error("temporal editor: target " + std::to_string(h) + " is not finite");
  const std::vector<double> old_targets = d.handle_target;
  d.handle_target = targets;
  QPResult res;
  try {
    res = d.run(d.opt.wc);
  } catch (...) {
    d.handle_target = old_targets;
    d.shifts_of(d.x);
    throw;
  }
  d.x = res.x;  // run() left `shift` at res.x
  d.last = d.stats(res);
  return d.last;
}

TemporalSnapbackStats TemporalEditor::release() {
  Impl& d = *impl_;
  if (!d.active) throw base::Error("temporal editor: release() without a drag");
  TemporalSnapbackStats st;
  st.active_before = d.last.active_constraints;
  st.min_ratio_before = d.last.min_ratio, st.max_ratio_before = d.last.max_ratio;
  st.after = d.last;
  if (d.last.active_constraints > 0) {
    st.needed = true;
    d.factorize(d.opt.snapback_handle_weight);
    const QPResult res = d.run(d.opt.snapback_handle_weight);
    d.x = res.x;
    st.after = d.stats(res);
  }
  d.active = false;
  return st;
}

}  // namespace troupe::crowd
