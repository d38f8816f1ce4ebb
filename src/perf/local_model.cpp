// The local-model factory and the checks every model shares.
#include "perf/local_model.h"
#include "base/error.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "base/text.h"
#include "perf/model_math.h"

namespace troupe::perf {

namespace {

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

void check_options(const LocalModelOptions& o) {
  auto fail = [](const std::string& what) { throw base::Error("local model options: " + what); };
  if (o.bases < 1) fail("bases must be at least 1, got " + std::to_string(o.bases));
  if (!(o.sigma_scale > 0.0) || !std::isfinite(o.sigma_scale))
    fail("sigma_scale must be a positive finite number, got " + number(o.sigma_scale));
  if (o.kernel == KernelType::polynomial) {
    if (o.poly_degree < 1) fail("poly_degree must be at least 1, got " + std::to_string(o.poly_degree));
    if (!(o.poly_c >= 0.0) || !std::isfinite(o.poly_c))
      fail("poly_c must be a finite number >= 0 (else (a'b + c)^p is not a kernel), got " + number(o.poly_c));
  } else if (o.kernel != KernelType::gaussian) {
    fail("unknown kernel type");
  }
  if (!(o.kcca_regularization >= 0.0) || !std::isfinite(o.kcca_regularization))
    fail("kcca_regularization must be a finite number >= 0, got " + number(o.kcca_regularization));
  if (!(o.ridge >= 0.0) || !std::isfinite(o.ridge)) fail("ridge must be a finite number >= 0, got " + number(o.ridge));
}

}  // namespace

namespace detail {

void validate_training_set(const TrainingSet& set, std::string_view model) {
  // Messages are only built on failure: this runs every frame.
  auto fail = [&](const std::string& what) {
    throw base::Error(std::string(model) + ": invalid training set: " + what);
  };
  if (set.m < 1) fail("m must be at least 1, got " + std::to_string(set.m));
  if (set.dx < 1) fail("dx must be at least 1, got " + std::to_string(set.dx));
  if (set.dy < 1) fail("dy must be at least 1, got " + std::to_string(set.dy));
  if (set.x == nullptr) fail("x is null");
  if (set.y == nullptr) fail("y is null");
  auto check = [&](const double* v, int cols, const char* what) {
    for (int i = 0; i < set.m; ++i)
      for (int j = 0; j < cols; ++j)
        if (!std::isfinite(v[static_cast<std::size_t>(i) * cols + j]))
          fail(std::string(what) + " has a non-finite value at row " + std::to_string(i) + ", column " +
               std::to_string(j));
  };
  check(set.x, set.dx, "x");
  check(set.y, set.dy, "y");
}

}  // namespace detail

namespace {

struct ModelEntry {
  std::string_view name;
  std::unique_ptr<LocalModel> (*make)(const LocalModelOptions&);
};

constexpr ModelEntry kModels[] = {
    {"kcca", detail::make_kcca_model},
    {"local_pca", detail::make_local_pca_model},
    {"local_linear", detail::make_local_linear_model},
    {"knn_blend", detail::make_knn_blend_model},
};

}  // namespace

std::vector<std::string> local_model_names() {
  std::vector<std::string> names;
  for (const ModelEntry& e : kModels) names.emplace_back(e.name);
  return names;
}

std::unique_ptr<LocalModel> make_local_model(std::string_view name, const LocalModelOptions& options) {
  for (const ModelEntry& e : kModels) {
    if (e.name == name) {
      check_options(options);
      return e.make(options);
    }
  }
  std::string valid;
  for (const ModelEntry& e : kModels) valid += (valid.empty() ? "" : ", ") + std::string(e.name);
  const std::string shown = name.empty() ? std::string("''") : base::quote_token(name, 64);
  throw base::Error("unknown local model " + shown + " (valid: " + valid + ")");
}

}  // namespace troupe::perf
