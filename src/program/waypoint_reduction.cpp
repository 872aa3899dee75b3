#include "haptictwin/program/waypoint_reduction.hpp"

#include <cmath>
#include <utility>

namespace haptictwin {

std::vector<std::size_t> reduceWaypoints(const std::vector<double>& times,
                                         const std::vector<double>& q, std::size_t num_joints,
                                         double tolerance) {
  const std::size_t n = times.size();
  if (n <= 2) {
    std::vector<std::size_t> all(n);
    for (std::size_t i = 0; i < n; ++i) all[i] = i;
    return all;
  }
  auto at = [&](std::size_t row, std::size_t j) { return q[row * num_joints + j]; };
  std::vector<bool> keep(n, false);
  keep.front() = keep.back() = true;
  std::vector<std::pair<std::size_t, std::size_t>> stack = {{0, n - 1}};
  while (!stack.empty()) {
    const auto [a, b] = stack.back();
    stack.pop_back();
    double worst = 0.0;
    std::size_t worst_i = a;
    for (std::size_t i = a + 1; i < b; ++i) {
      const double s = (times[i] - times[a]) / (times[b] - times[a]);
      for (std::size_t j = 0; j < num_joints; ++j) {
        const double d = std::abs(at(i, j) - ((1 - s) * at(a, j) + s * at(b, j)));
        if (d > worst) {
          worst = d;
          worst_i = i;
        }
      }
    }
    if (worst > tolerance) {
      keep[worst_i] = true;
      stack.push_back({a, worst_i});
      stack.push_back({worst_i, b});
    }
  }
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < n; ++i) {
    if (keep[i]) out.push_back(i);
  }
  return out;
}

}  // namespace haptictwin
