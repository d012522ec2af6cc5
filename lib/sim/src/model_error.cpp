#include "wolf/sim/model_error.hpp"

#include <algorithm>
#include <stdexcept>

#include "wolf/sim/sampled_disturbance.hpp"

namespace wolf {

ModelErrorDraw draw_model_error(const ModelErrorSettings& settings, std::uint64_t seed,
                                int agent_index) {
  if (!(settings.mass_fraction >= 0.0 && settings.mass_fraction < 1.0) ||
      !(settings.inertia_fraction >= 0.0 && settings.inertia_fraction < 1.0))
    throw std::invalid_argument("model error fractions must be in [0, 1)");
  if (settings.process == ModelErrorSettings::Process::kWorstCase)
    return {-settings.mass_fraction, -settings.inertia_fraction};
  // A stream of its own, independent of the disturbance's for the same agent.
  SplitMix64 rng(seed ^ (0x9E6C63D0676A9A99ULL * static_cast<std::uint64_t>(agent_index + 1)));
  const double a = 2.0 * rng.uniform() - 1.0, b = 2.0 * rng.uniform() - 1.0;
  return {a * settings.mass_fraction, b * settings.inertia_fraction};
}

Eigen::VectorXd control_effectiveness(const VectorLayout& controls, const ModelErrorDraw& error) {
  Eigen::VectorXd s(controls.size());
  int offset = 0;
  for (const auto& b : controls.blocks()) {
    const bool torque = b.name.rfind("torque", 0) == 0;
    s.segment(offset, b.size)
        .setConstant(1.0 / (1.0 + (torque ? error.inertia_error : error.mass_error)));
    offset += b.size;
  }
  return s;
}

double effectiveness_error_bound(const ModelErrorSettings& settings) {
  const double f = std::max(settings.mass_fraction, settings.inertia_fraction);
  return f / (1.0 - f);
}

}  // namespace wolf
