// Online local models (thesis §3.4): fitted every frame on the k nearest
// database poses of the current and the previous frame (m ≤ 16 pairs), then
// asked for one prediction.
//
//   x ∈ R^dx  model input: sensor positions and quaternions in the body frame
//             (7 numbers per sensor, dx = 7n)
//   y ∈ R^dy  model output: every joint's local rotation quaternion
//             (4 per joint, hemisphere-aligned across the training set)
//
// Precompute/solve split: fit() does the factorisations, predict() is a few
// matrix-vector products. After the first fit() with given (m_max, dx, dy) no
// further allocation happens (workspaces are kept), so the per-frame path
// stays allocation-free. Eigen stays inside the .cpp files.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace troupe::perf {

// m training pairs, row-major: x is m×dx, y is m×dy.
struct TrainingSet {
  int m = 0;
  int dx = 0;
  int dy = 0;
  const double* x = nullptr;
  const double* y = nullptr;
};

enum class KernelType { gaussian, polynomial };

struct LocalModelOptions {
  // kcca: kernel k(a,b) = exp(−‖a−b‖²/2σ²) with σ = σ_scale × the standard
  // deviation of the training inputs (likewise for outputs), or the
  // polynomial (aᵀb + c)^p.
  KernelType kernel = KernelType::gaussian;
  double sigma_scale = 1.0;
  double poly_c = 1.0;
  int poly_degree = 5;
  int bases = 5;                      // l: kept canonical bases (kcca), principal components (local_pca)
  double kcca_regularization = 1e-3;  // κ of regularised kernel CCA (Hardoon et al.), relative
  double ridge = 1e-3;                // λ of the least-squares steps and of local_linear, relative
};

class LocalModel {
 public:
  virtual ~LocalModel() = default;
  virtual std::string_view name() const = 0;
  // Throws base::Error for m < 1, dx < 1, dy < 1 or null data.
  virtual void fit(const TrainingSet& set) = 0;
  // y_out has dy entries. Only valid after fit().
  virtual void predict(const double* x, double* y_out) const = 0;
};

// "kcca", "local_pca", "local_linear", "knn_blend". Throws
// base::Error naming the valid names for any other.
std::unique_ptr<LocalModel> make_local_model(std::string_view name, const LocalModelOptions& options = {});
std::vector<std::string> local_model_names();

}  // namespace troupe::perf
