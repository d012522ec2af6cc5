#include "wolf/runner/tube_game.hpp"

#include "wolf/core/error.hpp"

namespace wolf {

TubeInputs tube_inputs(const ScenarioSpec& scenario, const BuiltScenario& built,
                       const ConfigSpec& config) {
  std::vector<Diagnostic> errors;
  for (std::size_t i = 0; i < scenario.agents.size(); ++i) {
    const AgentSpec& a = scenario.agents[i];
    const std::string path = "agents[" + std::to_string(i) + "]";
    if (a.model == ModelKind::kLinear)
      errors.push_back(scenario.sources.at(
          path + ".model", "--mode wolf tracks spacecraft and double_integrator agents only"));
    if (a.model == ModelKind::kDoubleIntegrator && !(a.accel_max_m_s2 > 0.0))
      errors.push_back(scenario.sources.at(
          path + ".accel_max_m_s2", "--mode wolf needs a control bound (the tubes tighten it)"));
  }
  // Phi' = -alpha Phi + ... is integrated by the game's RK4 step: alpha dt
  // beyond 1 loses accuracy (and beyond 2.78 stability).
  if (scenario.game && config.wolf.alpha_max_1_s * scenario.game->dt_s > 1.0)
    errors.push_back(
        config.sources.at("wolf.alpha_max_1_s",
                          "alpha_max_1_s * game.dt_s must not exceed 1 (the tube's RK4 step); "
                          "lower alpha_max_1_s to at most " +
                              std::to_string(1.0 / scenario.game->dt_s) + " or game.dt_s"));
  // The applied control is off by the disturbance's fraction and, with model
  // error, by the truth's control effectiveness s (model_error.hpp):
  // s (u + d) - u = (s - 1) (u + d) + d, at most (f_e (1 + f_d) + f_d) |u|.
  // Both are proportional to the control, so they enter D; the uniform mass
  // and inertia scale leaves the drift exact (Delta = 0).
  const double f_d = config.wolf.planned_disturbance_fraction
                         ? *config.wolf.planned_disturbance_fraction
                         : (scenario.disturbance ? scenario.disturbance->fraction : 0.0);
  const double f_e = scenario.model_error ? effectiveness_error_bound(*scenario.model_error) : 0.0;
  const double fraction = f_d + f_e * (1.0 + f_d);
  if (!(fraction < 1.0)) {
    const bool planned = config.wolf.planned_disturbance_fraction.has_value();
    const SourceMap& sources = planned ? config.sources : scenario.sources;
    errors.push_back(sources.at(
        planned ? "wolf.planned_disturbance_fraction" : "disturbance.fraction_of_control",
        "the control uncertainty the tubes plan for, f_d + f_e (1 + f_d) = " +
            std::to_string(fraction) +
            " with model error f_e, must be below 1 (it would cancel the whole control)"));
  }
  if (!errors.empty()) throw InputError(errors);
  TubeInputs inputs;
  for (std::size_t i = 0; i < scenario.agents.size(); ++i) {
    const AgentSpec& a = scenario.agents[i];
    inputs.agents.push_back({a.model == ModelKind::kSpacecraft
                                 ? TrackedAgent::Kind::kSpacecraft
                                 : TrackedAgent::Kind::kDoubleIntegrator,
                             a.dim, built.agents[i].model.get()});
  }
  inputs.disturbance_fraction = f_d;
  inputs.uncertainty_fraction = fraction;
  return inputs;
}

}  // namespace wolf
