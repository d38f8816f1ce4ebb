// The global_linear baseline: one ridge regression y = W·x + b over the whole
// motion database (the "global model" the thesis argues against, §3.4.1),
// fitted once when the pipeline starts.
#pragma once

#include <vector>

#include "perf/motion_database.h"

namespace troupe::perf {

class GlobalLinearModel {
 public:
  // λ = ridge × trace(XᵀX)/dx on the centred inputs.
  void fit(const MotionDatabase& db, double ridge);
  // x: #dx, y_out: #dy.
  void predict(const double* x, double* y_out) const;

 private:
  int dx_ = 0, dy_ = 0;
  std::vector<double> w_;  // dy × dx, column-major
  std::vector<double> x_mean_, y_mean_;
};

}  // namespace troupe::perf
