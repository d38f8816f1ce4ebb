// Even samples of a sequence, for reports and experiments that show a few
// of many clips, frames or variants.
#pragma once

#include <cstddef>
#include <vector>

namespace troupe::base {

// `count` indices spread evenly over [0, n): the first, the last and
// between, ascending, without repeats (all of them when count >= n).
inline std::vector<std::size_t> spread_indices(std::size_t n, std::size_t count) {
  std::vector<std::size_t> out;
  if (n == 0 || count == 0) return out;
  if (count >= n) {
    for (std::size_t i = 0; i < n; ++i) out.push_back(i);
    return out;
  }
  for (std::size_t i = 0; i < count; ++i) {
    const std::size_t v = count == 1 ? 0 : i * (n - 1) / (count - 1);
    if (out.empty() || out.back() != v) out.push_back(v);
  }
  return out;
}

// The items of v at spread_indices(v.size(), count).
template <typename T>
std::vector<T> spread(const std::vector<T>& v, std::size_t count) {
  std::vector<T> out;
  for (std::size_t i : spread_indices(v.size(), count)) out.push_back(v[i]);
  return out;
}

}  // namespace troupe::base
