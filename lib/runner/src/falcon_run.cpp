#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "wolf/core/error.hpp"
#include "wolf/core/statistics.hpp"
#include "wolf/falcon/falcon_solver.hpp"
#include "wolf/falcon/nash_certificate.hpp"
#include "wolf/runner/build_game.hpp"
#include "wolf/runner/constraint_metrics.hpp"
#include "wolf/runner/run_file.hpp"
#include "wolf/runner/run_modes.hpp"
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

// A scenario's game with its space-game terms, ready to solve.
struct PreparedGame {
  BuiltScenario built;
  Game game;
  SpaceGameModels models;
};

PreparedGame prepare_game(const ScenarioSpec& scenario) {
  PreparedGame p;
  p.built = build_scenario(scenario);
  p.game = build_game(scenario, p.built);
  p.models = make_space_game_models(scenario, p.built, p.game.layout);
  add_space_game_terms(scenario, p.models, p.game);
  p.game.finalize();
  return p;
}

// The laws flown by the truth simulation: the plans, the safe-mode agent's gated.
std::vector<const ControlLaw*> gated_laws(const std::vector<PiecewiseConstantControl>& plans,
                                          const GameTruthStates& states,
                                          std::vector<std::unique_ptr<SafeModeGate>>& gates) {
  std::vector<const ControlLaw*> laws;
  for (std::size_t i = 0; i < plans.size(); ++i) {
    laws.push_back(&plans[i]);
    if (states.safe_mode_agent() == static_cast<int>(i)) {
      gates.push_back(std::make_unique<SafeModeGate>(plans[i], states.safe_mode()));
      laws.back() = gates.back().get();
    }
  }
  return laws;
}

int whole_intervals(double span_s, double dt_s, const std::string& key, const std::string& file) {
  const double n = span_s / dt_s;
  if (std::abs(n - std::round(n)) > 1e-9 * std::max(1.0, n) || n < 0.5)
    throw InputError({{file, 0, 0, key, "must be a whole number of game.dt_s intervals"}});
  return static_cast<int>(std::lround(n));
}

// The previous plan shifted by `shift` knots onto a game of K intervals
// starting from the measured states (last knot and control held).
GameTrajectory shifted_plan(const GameTrajectory& previous, int shift, int K,
                            const std::vector<Eigen::VectorXd>& x_measured) {
  GameTrajectory z;
  for (std::size_t i = 0; i < previous.X.size(); ++i) {
    const Eigen::MatrixXd& X = previous.X[i];
    const Eigen::MatrixXd& U = previous.U[i];
    Eigen::MatrixXd Xs(X.rows(), K + 1), Us(U.rows(), K);
    for (int k = 0; k <= K; ++k) Xs.col(k) = X.col(std::min<Eigen::Index>(k + shift, X.cols() - 1));
    for (int k = 0; k < K; ++k) Us.col(k) = U.col(std::min<Eigen::Index>(k + shift, U.cols() - 1));
    Xs.col(0) = x_measured[i];
    z.X.push_back(std::move(Xs));
    z.U.push_back(std::move(Us));
  }
  return z;
}

// Appends `segment` to `all`. The sample at the junction is taken from the
// segment (inputs are right-continuous: the new plan's value from then on).
void append_truth(TruthResult& all, const TruthResult& segment) {
  if (all.t_s.size() == 0) {
    all = segment;
    return;
  }
  const Eigen::Index K0 = all.t_s.size() - 1, add = segment.t_s.size();
  auto grow = [&](Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
    a.conservativeResize(K0 + add, Eigen::NoChange);
    a.bottomRows(add) = b;
  };
  all.t_s.conservativeResize(K0 + add);
  all.t_s.tail(add) = segment.t_s;
  for (std::size_t i = 0; i < all.agents.size(); ++i) {
    grow(all.agents[i].x, segment.agents[i].x);
    grow(all.agents[i].u, segment.agents[i].u);
    grow(all.agents[i].d, segment.agents[i].d);
  }
  grow(all.coupled, segment.coupled);
  all.steps += segment.steps;
  all.events += segment.events;
  all.coupled_events.insert(all.coupled_events.end(), segment.coupled_events.begin(),
                            segment.coupled_events.end());
  all.t_reached_s = segment.t_reached_s;
}

struct StepRecord {
  double t_s;
  int scp_iterations, ipopt_iterations;
  double wall_time_s;
  FalconStatus status;
  bool fallback;
};

// Wall times and SCP iteration counts of the steps, for their statistics.
struct StepStatistics {
  std::vector<double> times, iterations;
  int fallbacks = 0;
  explicit StepStatistics(const std::vector<StepRecord>& steps) {
    for (const auto& s : steps) {
      times.push_back(s.wall_time_s);
      iterations.push_back(s.scp_iterations);
      fallbacks += s.fallback ? 1 : 0;
    }
  }
};

void write_steps(Hdf5Writer& h5, const std::vector<StepRecord>& steps) {
  const std::vector<std::string> columns = {"t_s",         "scp_iterations", "ipopt_iterations",
                                            "wall_time_s", "status",         "fallback"};
  Eigen::MatrixXd m(static_cast<Eigen::Index>(steps.size()), columns.size());
  for (std::size_t j = 0; j < steps.size(); ++j) {
    const StepRecord& s = steps[j];
    m.row(static_cast<Eigen::Index>(j)) << s.t_s, s.scp_iterations, s.ipopt_iterations,
        s.wall_time_s, static_cast<double>(s.status), s.fallback ? 1.0 : 0.0;
  }
  const StepStatistics stats(steps);
  const std::vector<double>& times = stats.times;
  const std::vector<double>& iterations = stats.iterations;
  h5.write_matrix("/solver/steps", m);
  h5.set_attribute("/solver/steps", "columns", columns);
  h5.set_attribute("/solver/steps", "status_names",
                   std::vector<std::string>{"converged", "max_iterations", "failed"});
  h5.create_group("/solver/summary");
  h5.set_attribute("/solver/summary", "steps", static_cast<std::int64_t>(steps.size()));
  h5.set_attribute("/solver/summary", "median_step_time_s", percentile(times, 0.5));
  h5.set_attribute("/solver/summary", "p90_step_time_s", percentile(times, 0.9));
  h5.set_attribute("/solver/summary", "median_scp_iterations", percentile(iterations, 0.5));
}

// The game metrics and the constraint accounting of a run; returns their summary lines.
std::string write_run_metrics(Hdf5Writer& h5, const ScenarioSpec& scenario,
                              const PreparedGame& prepared, const TruthResult& truth,
                              const GameTruthStates& states) {
  return write_game_metrics(h5, scenario, prepared.models, prepared.game.layout, truth, states) +
         write_constraint_metrics(h5, account_constraints(prepared.game, truth));
}

}  // namespace

RunReport run_falcon(const ScenarioSpec& scenario, const ConfigSpec& config,
                     const RunOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const PreparedGame prepared = prepare_game(scenario);
  const BuiltScenario& built = prepared.built;
  const Game& game = prepared.game;
  const SpaceGameModels& models = prepared.models;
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
  const std::vector<const ControlLaw*> laws = gated_laws(plans, truth_states, gates);
  const TruthResult truth = fly(scenario, config, built, laws, options.seed, truth_states.states());

  const double wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  FalconRecord falcon{&game, &result, &gaps, inequality_blocks(game)};
  RunRecord record{&scenario, &config,     &built,  &truth, options.seed,
                   "falcon",  wall_time_s, &falcon, {}};
  std::string metrics_summary;
  record.write_metrics = [&](Hdf5Writer& h5) {
    metrics_summary = write_run_metrics(h5, scenario, prepared, truth, truth_states);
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

RunReport run_receding_horizon(const ScenarioSpec& scenario, const ConfigSpec& config,
                               const RunOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const PreparedGame prepared = prepare_game(scenario);
  const BuiltScenario& built = prepared.built;
  const Game& base = prepared.game;
  const RecedingHorizonConfig& rh = config.receding_horizon;
  const int replan = whole_intervals(rh.replan_interval_s, base.dt_s,
                                     "receding_horizon.replan_interval_s", config.file);
  const int horizon =
      whole_intervals(rh.horizon_s, base.dt_s, "receding_horizon.horizon_s", config.file);
  const GameTruthStates truth_states(scenario, prepared.models, base.layout);
  const FalconSettings settings = falcon_settings(config.falcon);

  std::vector<Eigen::VectorXd> x_measured, coupled_values;
  for (const auto& a : built.agents) x_measured.push_back(a.x0);
  TruthResult truth;
  std::vector<StepRecord> steps;
  GameTrajectory previous;
  for (int k0 = 0; k0 < base.intervals; k0 += replan) {
    const auto step_start = std::chrono::steady_clock::now();
    Game game = base;
    game.t0_s = base.time(k0);
    game.intervals = std::min(horizon, base.intervals - k0);
    for (std::size_t i = 0; i < game.players.size(); ++i) game.players[i].x0 = x_measured[i];
    // The jammer's detection budget left: what the truth has already spent
    // (the detection intensity is the first coupled state) is gone.
    if (prepared.models.jamming && !coupled_values.empty())
      for (auto& c : game.constraints)
        if (c.timing == Constraint::Timing::kIntegral && c.name == "detection_budget")
          c.integral_bound = prepared.models.jamming->intensity_bound() - coupled_values[0](0);
    game.finalize();
    const GameTrajectory guess = previous.X.empty()
                                     ? zero_control_rollout(game)
                                     : shifted_plan(previous, replan, game.intervals, x_measured);
    FalconSolver solver(game, settings);
    const FalconResult result = solver.solve(guess);
    // A step that does not converge flies the previous plan, shifted.
    const bool fallback = result.status != FalconStatus::kConverged && !previous.X.empty();
    const GameTrajectory plan = fallback ? guess : result.trajectory;
    steps.push_back(
        {game.t0_s, result.iterations, result.ipopt_iterations,
         std::chrono::duration<double>(std::chrono::steady_clock::now() - step_start).count(),
         result.status, fallback});

    const int fly_intervals = std::min(replan, game.intervals);
    std::vector<PiecewiseConstantControl> plans;
    for (std::size_t i = 0; i < built.agents.size(); ++i)
      plans.push_back(plan_law(game, plan.U[i]));
    std::vector<std::unique_ptr<SafeModeGate>> gates;
    const std::vector<const ControlLaw*> laws = gated_laws(plans, truth_states, gates);
    const TruthResult segment =
        fly_segment(scenario, config, built, laws, options.seed, truth_states.states(), game.t0_s,
                    game.time(fly_intervals), x_measured, coupled_values);
    append_truth(truth, segment);
    for (std::size_t i = 0; i < x_measured.size(); ++i)
      x_measured[i] = segment.agents[i].x.bottomRows(1).transpose();
    coupled_values.clear();
    int column = 0;
    for (const CoupledState* c : truth_states.states()) {
      coupled_values.push_back(
          segment.coupled.bottomRows(1).middleCols(column, c->layout().size()).transpose());
      column += c->layout().size();
    }
    previous = plan;
    if (options.progress) {
      const std::vector<double> times = StepStatistics(steps).times;
      std::fprintf(stderr, "\r  t = %.0f / %.0f s, %zu steps, median step %.3f s",
                   game.time(fly_intervals), scenario.duration_s, steps.size(),
                   percentile(times, 0.5));
      std::fflush(stderr);
    }
  }
  if (options.progress) std::fprintf(stderr, "\n");

  const double wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  RunRecord record{&scenario,   &config,     &built,  &truth, options.seed,
                   "falcon-rh", wall_time_s, nullptr, {}};
  std::string metrics_summary;
  record.write_metrics = [&](Hdf5Writer& h5) {
    write_steps(h5, steps);
    metrics_summary = write_run_metrics(h5, scenario, prepared, truth, truth_states);
  };
  write_run_file(options.output_path, record);
  const StepStatistics stats(steps);
  char line[512];
  std::snprintf(line, sizeof line,
                "falcon-rh: %zu steps (look-ahead %.1f s, replan every %.1f s), median %.0f SCP "
                "iterations, step time median %.3f s, p90 %.3f s, %d fallbacks\n",
                steps.size(), rh.horizon_s, rh.replan_interval_s, percentile(stats.iterations, 0.5),
                percentile(stats.times, 0.5), percentile(stats.times, 0.9), stats.fallbacks);
  const std::string summary = "scenario " + scenario.name + " (mode falcon-rh)\n" + line +
                              truth_summary(built, truth) + metrics_summary + "wrote " +
                              options.output_path + "\n";
  return {summary, wall_time_s};
}

}  // namespace wolf
