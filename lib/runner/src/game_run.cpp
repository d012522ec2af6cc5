#include "wolf/runner/game_run.hpp"

#include <algorithm>
#include <cmath>

#include "wolf/core/error.hpp"
#include "wolf/runner/build_game.hpp"
#include "wolf/runner/constraint_metrics.hpp"

namespace wolf {

PreparedGame prepare_game(const ScenarioSpec& scenario, const ConfigSpec* config, TubeGame* tubes) {
  PreparedGame p;
  p.built = build_scenario(scenario);
  const TubeInputs tracked = tubes ? tube_inputs(scenario, p.built, *config) : TubeInputs{};
  p.game =
      build_game(scenario, p.built,
                 tubes ? tube_augmentation(tracked, config->wolf, *tubes) : PlayerAugmentation{});
  // A plan converged to eps_feas keeps every row as written.
  if (config) p.game.constraint_backoff = config->falcon.scvx.eps_feas;
  // A game section names spacecraft, which need the chief orbit.
  if (scenario.game)
    for (const auto& section : scenario.game->sections) {
      p.games.push_back(section->build({*p.built.chief, p.game.layout, p.built.layout}));
      p.games.back()->add_terms(p.game);
    }
  p.game.finalize();
  if (tubes) make_robust(p.game, config->wolf, config->sources, *tubes);
  return p;
}

int whole_intervals(double span_s, double dt_s, const std::string& key, const SourceMap& sources) {
  const double n = span_s / dt_s;
  if (std::abs(n - std::round(n)) > 1e-9 * std::max(1.0, n) || n < 0.5)
    throw InputError({sources.at(key, "must be a whole number of game.dt_s intervals")});
  return static_cast<int>(std::lround(n));
}

namespace {

// The run's sizes against the config's `limits` (ResourceLimits).
void check_resource_limits(const ScenarioSpec& scenario, const ConfigSpec& config) {
  std::vector<Diagnostic> errors;
  // `count` samples of `what` (spaced by `spacing`) against the limit `key`.
  const auto check = [&](double count, long limit, const std::string& what,
                         const std::string& spacing, const std::string& key) {
    if (count <= static_cast<double>(limit)) return;
    errors.push_back(scenario.sources.at(
        "duration_s", format_number(scenario.duration_s) + " s at " + spacing + " is " +
                          format_number(std::ceil(count)) + " " + what + ", more than limits." +
                          key + " = " + std::to_string(limit) + " (a config raises it)"));
  };
  const double sample_dt_s = std::min(config.output_dt_s, config.output_check_dt_s);
  check(scenario.duration_s / sample_dt_s, config.limits.max_output_samples, "truth samples",
        "output.dt_s / check_dt_s = " + format_number(sample_dt_s) + " s", "max_output_samples");
  if (scenario.game)
    check(scenario.duration_s / scenario.game->dt_s, config.limits.max_game_intervals,
          "game intervals", "game.dt_s = " + format_number(scenario.game->dt_s) + " s",
          "max_game_intervals");
  if (scenario.disturbance)
    check(scenario.duration_s / scenario.disturbance->interval_s,
          config.limits.max_disturbance_draws, "disturbance draws",
          "disturbance.interval_s = " + format_number(scenario.disturbance->interval_s) + " s",
          "max_disturbance_draws");
  if (!errors.empty()) throw InputError(errors);
}

}  // namespace

void validate_run(const ScenarioSpec& scenario, const ConfigSpec& config, const std::string& mode) {
  check_resource_limits(scenario, config);
  if (mode == "propagate") {
    build_scenario(scenario);
    return;
  }
  TubeGame tubes;
  const PreparedGame prepared = prepare_game(scenario, &config, mode == "wolf" ? &tubes : nullptr);
  if (mode == "falcon") return;
  const RecedingHorizonConfig& rh = config.receding_horizon;
  whole_intervals(rh.replan_interval_s, prepared.game.dt_s, "receding_horizon.replan_interval_s",
                  config.sources);
  whole_intervals(rh.horizon_s, prepared.game.dt_s, "receding_horizon.horizon_s", config.sources);
}

PiecewiseConstantControl plan_law(const Game& game, const Eigen::MatrixXd& U) {
  std::vector<PiecewiseConstantControl::Segment> segments;
  for (int k = 0; k < game.intervals; ++k)
    segments.push_back({game.time(k), game.time(k + 1), U.col(k)});
  return PiecewiseConstantControl(static_cast<int>(U.rows()), std::move(segments));
}

std::vector<const ControlLaw*> gated_laws(const std::vector<const ControlLaw*>& laws,
                                          const GameTruthStates& states,
                                          std::vector<std::unique_ptr<ShutdownGate>>& gates) {
  std::vector<const ControlLaw*> flown = laws;
  for (const AgentShutdown& off : states.shutdowns()) {
    const auto i = static_cast<std::size_t>(off.agent);
    gates.push_back(std::make_unique<ShutdownGate>(*flown[i], off));
    flown[i] = gates.back().get();
  }
  return flown;
}

std::string write_run_metrics(Hdf5Writer& h5, const ConfigSpec& config,
                              const PreparedGame& prepared, const TruthResult& truth,
                              const TruthResult& checked, const GameTruthStates& states) {
  std::vector<ConstraintAccount> accounts =
      account_constraints(prepared.game, checked, states, config.integrator);
  for (ConstraintAccount& a : account_actuators(prepared.built, checked, config.falcon.ipopt_tol))
    accounts.push_back(std::move(a));
  std::string summary;
  for (const auto& g : prepared.games) summary += g->write_metrics(h5, truth, states);
  return summary + write_constraint_metrics(h5, accounts);
}

}  // namespace wolf
