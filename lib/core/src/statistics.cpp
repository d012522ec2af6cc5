#include "wolf/core/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace wolf {

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(pos);
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

Interval wilson_interval(int successes, int trials) {
  if (trials <= 0 || successes < 0 || successes > trials)
    throw std::invalid_argument("Wilson interval needs 0 <= successes <= trials, trials > 0");
  constexpr double z = 1.959963984540054;  // 97.5 % normal quantile
  const double n = trials, p = successes / n, z2 = z * z;
  const double centre = (p + z2 / (2 * n)) / (1 + z2 / n);
  const double half = z * std::sqrt(p * (1 - p) / n + z2 / (4 * n * n)) / (1 + z2 / n);
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

}  // namespace wolf
