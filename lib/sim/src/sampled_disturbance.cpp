#include "wolf/sim/sampled_disturbance.hpp"

#include <cmath>
#include <stdexcept>

namespace wolf {

std::uint64_t SplitMix64::next() {
  std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

namespace {

// Uniform direction on the unit sphere of dimension n (rejection from the cube).
Eigen::VectorXd unit_direction(SplitMix64& rng, int n) {
  for (;;) {
    Eigen::VectorXd v(n);
    for (int i = 0; i < n; ++i) v(i) = 2.0 * rng.uniform() - 1.0;
    const double r = v.norm();
    if (r > 1e-3 && r <= 1.0) return v / r;
  }
}

}  // namespace

SampledDisturbance::SampledDisturbance(const VectorLayout& controls,
                                       const DisturbanceSettings& settings, std::uint64_t seed,
                                       int agent_index, double duration_s)
    : controls_(controls), settings_(settings) {
  if (!(settings.fraction >= 0.0) || !(settings.interval_s > 0.0))
    throw std::invalid_argument("disturbance fraction must be >= 0 and interval > 0");
  SplitMix64 rng(seed ^ (0xD1B54A32D192ED03ULL * static_cast<std::uint64_t>(agent_index + 1)));
  const auto intervals = static_cast<std::size_t>(std::ceil(duration_s / settings.interval_s)) + 1;
  for (std::size_t j = 0; j < intervals; ++j) {
    Eigen::VectorXd e(controls.size());
    int offset = 0;
    for (const auto& b : controls.blocks()) {
      const Eigen::VectorXd dir = unit_direction(rng, b.size);
      // Uniform in the ball: radius r^(1/n) of a uniform draw.
      const double radius = settings.process == DisturbanceSettings::Process::kWorstCase
                                ? 1.0
                                : std::pow(rng.uniform(), 1.0 / b.size);
      e.segment(offset, b.size) = radius * dir;
      offset += b.size;
    }
    directions_.push_back(std::move(e));
  }
}

void SampledDisturbance::disturbance(double t, const VecRef& u, VecOut d) const {
  const auto j = std::min(static_cast<std::size_t>(std::max(t, 0.0) / settings_.interval_s),
                          directions_.size() - 1);
  int offset = 0;
  for (const auto& b : controls_.blocks()) {
    d.segment(offset, b.size) = settings_.fraction * u.segment(offset, b.size).norm() *
                                directions_[j].segment(offset, b.size);
    offset += b.size;
  }
}

std::vector<double> SampledDisturbance::breakpoints() const {
  std::vector<double> times;
  for (std::size_t j = 1; j < directions_.size(); ++j) times.push_back(j * settings_.interval_s);
  return times;
}

}  // namespace wolf
