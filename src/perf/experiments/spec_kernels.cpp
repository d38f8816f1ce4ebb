// kernels (fig. 3.11): kcca with Gaussian kernels of three widths against
// polynomial kernels of degrees 1..7, one database. kernels.csv: the
// metrics, then kernel (gaussian or polynomial), sigma_scale (the Gaussian's
// width × the training inputs' spread), poly_degree and poly_c (the
// polynomial's); a bar chart of the joint angle error.
#include <fmt/core.h>

#include <cmath>

#include "perf/experiments/driver.h"
#include "perf/experiments/experiments.h"
#include "perf/experiments/finding_text.h"

namespace troupe::perf::experiments {

namespace {

std::vector<double> sigmas(const Context& ctx) {
  return ctx.quick ? std::vector<double>{1.0} : std::vector<double>{0.5, 1.0, 2.0};
}
std::vector<int> degrees(const Context& ctx) {
  return ctx.quick ? std::vector<int>{1, 5} : std::vector<int>{1, 2, 3, 4, 5, 6, 7};
}

std::vector<Trial> trials(const Context& ctx) {
  Trial t = one_database_trial(ctx, "kernels");
  perf::PipelineOptions base = ctx.pipeline;
  base.method = perf::Method::kcca;
  for (double s : sigmas(ctx)) {
    perf::EvalVariant v{fmt::format("gaussian {:g}σ", s), base};
    v.pipeline.model.kernel = perf::KernelType::gaussian;
    v.pipeline.model.sigma_scale = s * ctx.pipeline.model.sigma_scale;
    t.variants.push_back(std::move(v));
  }
  for (int p : degrees(ctx)) {
    perf::EvalVariant v{fmt::format("poly p={}", p), base};
    v.pipeline.model.kernel = perf::KernelType::polynomial;
    v.pipeline.model.poly_degree = p;
    t.variants.push_back(std::move(v));
  }
  return {std::move(t)};
}

void row(const Context&, const TrialRun& run, std::size_t v, Row& row) {
  const auto& mo = run.trial.variants[v].pipeline.model;
  const bool g = mo.kernel == perf::KernelType::gaussian;
  row.cells.resize(row.cells.size() + 4);  // empty: the other kernel's parameters
  Cell* c = &row.cells[row.cells.size() - 4];
  c[0] = std::string(g ? "gaussian" : "polynomial");
  if (g) {
    c[1] = mo.sigma_scale;
  } else {
    c[2] = static_cast<long long>(mo.poly_degree);
    c[3] = mo.poly_c;
  }
}

void charts(const Context&, Outcome& o) {
  add_chart(o, angle_bar_chart("kernels.png",
                               fmt::format("kcca kernels: joint angle error ({} test frames)", o.test_frames)));
}

// The row of lowest joint angle error among the rows [first, last).
std::size_t best_in(const Table& t, std::size_t first, std::size_t last) {
  std::size_t b = first;
  for (std::size_t i = first + 1; i < last; ++i)
    if (t.real(i, "mjae_deg") < t.real(b, "mjae_deg")) b = i;
  return b;
}

std::string finding(const Context& ctx, const Outcome& o) {
  const Table& t = o.tables[0];
  const std::size_t gaussians = sigmas(ctx).size();
  const Row& bg = t.rows[best_in(t, 0, gaussians)];
  const Row& bp = t.rows[best_in(t, gaussians, t.rows.size())];
  const double g = t.real(bg, "mjae_deg"), p = t.real(bp, "mjae_deg");
  const double diff = p - g;
  const double rel = 100.0 * diff / g;
  std::string f = fmt::format(
      "kcca with different kernels{} on {} (database of {} frames): by mean joint angle error {}. The best Gaussian "
      "({}, "
      "{}) and the best polynomial kernel ({}, {}) differ by {:+.2f}° ({:+.1f}%): {}.",
      quick_note(ctx), protocol(o, ctx), o.db_frames, ranking(t), bg.label, deg(g), bp.label, deg(p), diff, rel,
      std::abs(rel) < 5 ? "not a significant difference, as the thesis found"
                        : (diff > 0 ? "the Gaussian is clearly better, more than the thesis's 'not significant'"
                                    : "the polynomial is clearly better, unlike the thesis, where the Gaussian worked "
                                      "well in all examples"));
  double low = 0, high = 0;
  int nl = 0, nh = 0;
  for (std::size_t i = gaussians; i < t.rows.size(); ++i) {
    const auto degree = static_cast<int>(t.real(i, "poly_degree"));
    (degree < 5 ? low : high) += t.real(i, "mjae_deg");
    ++(degree < 5 ? nl : nh);
  }
  if (nl > 0 && nh > 0) {
    low /= nl;
    high /= nh;
    f += fmt::format(" Polynomial degrees below 5 average {}, degrees 5 and up {}: {}.", deg(low), deg(high),
                     low > high ? "the low degrees are worse, as the thesis found"
                                : "the low degrees are not worse, unlike the thesis (slightly worse for p < 5)");
  }
  return f;
}

}  // namespace

Spec kernels_spec() {
  // A spec reads as a table:
  // clang-format off
  return {.name = "kernels", .figure = "fig. 3.11",
          .summary = "kcca with Gaussian kernels (width x0.5, 1, 2) vs polynomial degrees 1-7",
          .columns = {{"kernel", "", Format::text}, {"sigma_scale", "", Format::general},
                      {"poly_degree", "", Format::integer}, {"poly_c", "", Format::general}},
          .trials = trials, .row = row, .charts = charts, .finding = finding};
  // clang-format on
}

}  // namespace troupe::perf::experiments
