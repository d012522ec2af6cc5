#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "wolf/core/error.hpp"
#include "wolf/core/statistics.hpp"
#include "wolf/falcon/best_response_iteration.hpp"
#include "wolf/falcon/falcon_solver.hpp"
#include "wolf/falcon/nash_certificate.hpp"
#include "wolf/games/truth_states.hpp"
#include "wolf/runner/constraint_metrics.hpp"
#include "wolf/runner/game_run.hpp"
#include "wolf/runner/run_file.hpp"
#include "wolf/runner/run_modes.hpp"

namespace wolf {
namespace {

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

// "best responses from the plan: <outcome> after N moves (<player> <moves>, ...),
// largest relative gap G", then every player's cost after each move.
std::string best_response_summary(const BestResponseIteration& it, const Game& game) {
  std::vector<int> moves(game.players.size(), 0);
  for (const BestResponseRound& r : it.rounds) ++moves[static_cast<std::size_t>(r.player)];
  std::string s = std::string("  best responses from the plan: ") + to_string(it.outcome) +
                  " after " + std::to_string(it.rounds.size()) + " moves (";
  char part[160];
  for (std::size_t i = 0; i < moves.size(); ++i) {
    std::snprintf(part, sizeof part, "%s%s %d", i ? ", " : "", game.players[i].name.c_str(),
                  moves[i]);
    s += part;
  }
  std::snprintf(part, sizeof part, "), largest relative gap %.3e", largest_relative_gap(it.gaps));
  s += part;
  for (const NashGap& g : it.gaps)  // why no best response could be taken
    if (it.outcome == BestResponseOutcome::kStuck && !succeeded(g.status))
      s += "; " + g.player + "'s best response: " + to_string(g.status) +
           (g.message.empty() ? "" : " (" + g.message + ")");
  s += "\n";
  if (it.rounds.empty()) return s;
  s += "    costs after each move:";
  for (const BestResponseRound& r : it.rounds) {
    s += " [";
    for (std::size_t i = 0; i < r.costs.size(); ++i) {
      std::snprintf(part, sizeof part, "%s%.6g", i ? " " : "", r.costs[i]);
      s += part;
    }
    s += "]";
  }
  return s + "\n";
}

}  // namespace

RunReport run_falcon(const ScenarioSpec& scenario, const ConfigSpec& config,
                     const RunOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const PreparedGame prepared = prepare_game(scenario, &config);
  const BuiltScenario& built = prepared.built;
  const Game& game = prepared.game;
  FalconSolver solver(game, falcon_settings(config.falcon));
  const FalconResult result = solver.solve(zero_control_rollout(game));
  if (result.status == FalconStatus::kFailed) throw RunError("FALCON failed: " + result.message);

  std::vector<NashGap> gaps;
  BestResponseIteration best_responses;
  const bool iterate = config.falcon.best_responses.max_rounds > 0;
  if (config.falcon.nash_certificate) {
    GameEvaluator evaluator(game);
    gaps = nash_certificate(evaluator, result.trajectory, certificate_options(config.falcon));
    if (iterate)
      best_responses =
          iterate_best_responses(evaluator, result.trajectory, gaps,
                                 certificate_options(config.falcon), config.falcon.best_responses);
  }

  std::vector<PiecewiseConstantControl> plans;
  std::vector<const ControlLaw*> plan_laws;
  for (std::size_t i = 0; i < built.agents.size(); ++i)
    plans.push_back(plan_law(game, result.trajectory.U[i]));
  for (const auto& p : plans) plan_laws.push_back(&p);
  const GameTruthStates truth_states(prepared.games);
  std::vector<std::unique_ptr<ShutdownGate>> gates;
  const std::vector<const ControlLaw*> laws = gated_laws(plan_laws, truth_states, gates);
  const TruthResult checked = fly(scenario, config, built, laws, options.seed,
                                  truth_states.states(), check_subdivision(config));
  const TruthResult truth = every_nth(checked, check_subdivision(config));

  const double wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  FalconRecord falcon{&game, &result, &gaps, inequality_blocks(game),
                      iterate ? &best_responses : nullptr};
  RunRecord record{&scenario, &config,     &built,  &truth, options.seed,
                   "falcon",  wall_time_s, &falcon, {}};
  std::string metrics_summary;
  record.write_metrics = [&](Hdf5Writer& h5) {
    metrics_summary = write_run_metrics(h5, config, prepared, truth, checked, truth_states);
  };
  write_run_file(options.output_path, record);
  char tail[256];
  std::snprintf(tail, sizeof tail, " in %.3f s\n", wall_time_s);
  const std::string summary =
      "scenario " + scenario.name + " (mode falcon): " + std::to_string(game.intervals) +
      " intervals of " + std::to_string(game.dt_s) + " s\n" + solver_summary(result, gaps) +
      (iterate ? best_response_summary(best_responses, game) : std::string()) +
      truth_summary(built, truth) + metrics_summary + "wrote " + options.output_path + tail;
  return {summary, wall_time_s};
}

}  // namespace wolf
