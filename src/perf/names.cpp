#include "perf/names.h"

#include "base/error.h"

namespace troupe::perf {

namespace {

struct MethodName {
  Method method;
  std::string_view name;
};

// In the evaluation's order.
constexpr MethodName kMethods[] = {
    {Method::ik, "ik"},
    {Method::knn_blend, "knn_blend"},
    {Method::local_pca, "local_pca"},
    {Method::local_linear, "local_linear"},
    {Method::global_linear, "global_linear"},
    {Method::kcca, "kcca"},
};

}  // namespace

std::string_view to_string(Method method) {
  for (const auto& m : kMethods)
    if (m.method == method) return m.name;
  return "?";
}

Method parse_method(std::string_view name) {
  for (const auto& m : kMethods)
    if (m.name == name) return m.method;
  std::string all;
  for (const auto& m : kMethods) all += (all.empty() ? "" : ", ") + std::string(m.name);
  throw base::Error("unknown method '" + std::string(name) + "' (expected one of " + all + ")");
}

const std::vector<Method>& all_methods() {
  static const std::vector<Method> methods = [] {
    std::vector<Method> v;
    for (const auto& m : kMethods) v.push_back(m.method);
    return v;
  }();
  return methods;
}

std::vector<std::string> method_names() {
  std::vector<std::string> names;
  for (const auto& m : kMethods) names.emplace_back(m.name);
  return names;
}

bool is_local_model(Method method) { return method != Method::ik && method != Method::global_linear; }

}  // namespace troupe::perf
