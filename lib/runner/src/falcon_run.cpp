#include <chrono>
#include <cstdio>

#include "wolf/core/error.hpp"
#include "wolf/falcon/falcon_solver.hpp"
#include "wolf/falcon/nash_certificate.hpp"
#include "wolf/runner/build_game.hpp"
#include "wolf/runner/propagate_run.hpp"
#include "wolf/runner/run_file.hpp"
#include "wolf/runner/space_games.hpp"

namespace wolf {
namespace {

FalconSettings falcon_settings(const FalconConfig& c) {
  FalconSettings s;
  s.scvx = c.scvx;
  s.ipopt.tol = c.ipopt_tol;
  s.ipopt.max_iter = c.ipopt_max_iter;
  s.ipopt.mehrotra = c.ipopt_mehrotra;
  s.proximal_weight = c.proximal_weight;
  return s;
}

// Zero-order hold of the plan's controls on [t_k, t_k+1).
PiecewiseConstantControl plan_law(const Game& game, const Eigen::MatrixXd& U) {
  std::vector<PiecewiseConstantControl::Segment> segments;
  for (int k = 0; k < game.intervals; ++k)
    segments.push_back({game.time(k), game.time(k + 1), U.col(k)});
  return PiecewiseConstantControl(static_cast<int>(U.rows()), std::move(segments));
}

std::string solver_summary(const FalconResult& r, const std::vector<NashGap>& gaps) {
  char line[512];
  std::snprintf(line, sizeof line,
                "falcon: %s after %d SCP iterations (%d Ipopt iterations), %.3f s, final "
                "infeasibility %.2e\n",
                to_string(r.status), r.iterations, r.ipopt_iterations, r.total_time_s,
                r.final_infeasibility);
  std::string s = line;
  if (!r.message.empty()) s += "  " + r.message + "\n";
  for (const NashGap& g : gaps) {
    std::snprintf(line, sizeof line,
                  "  nash gap %s: %.3e (relative %.3e; cost %.6g, best response %.6g, %s)\n",
                  g.player.c_str(), g.gap, g.relative_gap, g.equilibrium_cost, g.best_response_cost,
                  to_string(g.status));
    s += line;
  }
  return s;
}

}  // namespace

RunReport run_falcon(const ScenarioSpec& scenario, const ConfigSpec& config,
                     const RunOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const BuiltScenario built = build_scenario(scenario);
  Game game = build_game(scenario, built);
  const SpaceGameModels models = make_space_game_models(scenario, built, game.layout);
  add_space_game_terms(scenario, models, game);
  game.finalize();
  FalconSolver solver(game, falcon_settings(config.falcon));
  const FalconResult result = solver.solve(zero_control_rollout(game));
  if (result.status == FalconStatus::kFailed) throw RunError("FALCON failed: " + result.message);

  std::vector<NashGap> gaps;
  if (config.falcon.nash_certificate) {
    GameEvaluator evaluator(game);
    IpoptOptions options_cert;
    options_cert.tol = config.falcon.certificate_tol;
    options_cert.max_iter = config.falcon.ipopt_max_iter;
    gaps = nash_certificate(evaluator, result.trajectory, options_cert);
  }

  std::vector<PiecewiseConstantControl> plans;
  for (std::size_t i = 0; i < built.agents.size(); ++i)
    plans.push_back(plan_law(game, result.trajectory.U[i]));
  const GameTruthStates truth_states(scenario, models, game.layout);
  std::vector<std::unique_ptr<SafeModeGate>> gates;
  std::vector<const ControlLaw*> laws;
  for (std::size_t i = 0; i < plans.size(); ++i) {
    laws.push_back(&plans[i]);
    if (truth_states.safe_mode_agent() == static_cast<int>(i)) {
      gates.push_back(std::make_unique<SafeModeGate>(plans[i], truth_states.safe_mode()));
      laws.back() = gates.back().get();
    }
  }
  const TruthResult truth = fly(scenario, config, built, laws, options.seed, truth_states.states());

  const double wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  FalconRecord falcon{&game, &result, &gaps, inequality_blocks(game)};
  RunRecord record{&scenario,    &config,  &built,      &truth,
                   options.seed, "falcon", wall_time_s, &falcon};
  std::string metrics_summary;
  record.write_metrics = [&](Hdf5Writer& h5) {
    metrics_summary = write_game_metrics(h5, scenario, models, game.layout, truth, truth_states);
  };
  write_run_file(options.output_path, record);
  char tail[256];
  std::snprintf(tail, sizeof tail, " in %.3f s\n", wall_time_s);
  const std::string summary =
      "scenario " + scenario.name + " (mode falcon): " + std::to_string(game.intervals) +
      " intervals of " + std::to_string(game.dt_s) + " s\n" + solver_summary(result, gaps) +
      truth_summary(built, truth) + metrics_summary + "wrote " + options.output_path + tail;
  return {summary, wall_time_s};
}

}  // namespace wolf
