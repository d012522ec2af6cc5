#pragma once
// Small statistics used by run summaries: percentiles with linear
// interpolation between order statistics, and the Wilson score interval of a
// binomial proportion.
#include <vector>

namespace wolf {

// q in [0, 1]; NaN for an empty sample. percentile(v, 0.5) is the median.
double percentile(std::vector<double> values, double q);

struct Interval {
  double low, high;
};
// 95 % Wilson score interval for `successes` out of `trials` (> 0).
Interval wilson_interval(int successes, int trials);

}  // namespace wolf
