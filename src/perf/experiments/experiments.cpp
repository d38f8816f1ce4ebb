#include "perf/experiments/experiments.h"

namespace troupe::perf::experiments {

const std::vector<Spec>& all_specs() {
  static const std::vector<Spec> specs = {sensors_spec(), features_spec(), baselines_spec(), sparse_db_spec(),
                                          kernels_spec(), bases_spec(),    db_size_spec()};
  return specs;
}

const Spec* find_spec(const std::string& name) {
  for (const Spec& s : all_specs())
    if (s.name == name) return &s;
  return nullptr;
}

std::string names_text() {
  std::string s;
  for (const Spec& e : all_specs()) s += (s.empty() ? "" : ", ") + e.name;
  return s;
}

}  // namespace troupe::perf::experiments
