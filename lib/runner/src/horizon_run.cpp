#include <algorithm>
#include <chrono>
#include <cstdio>
#include <limits>
#include <optional>

#include "wolf/core/error.hpp"
#include "wolf/core/statistics.hpp"
#include "wolf/falcon/nash_certificate.hpp"
#include "wolf/mpc/receding_horizon.hpp"
#include "wolf/runner/game_run.hpp"
#include "wolf/runner/output_schema.hpp"
#include "wolf/runner/run_file.hpp"
#include "wolf/runner/run_modes.hpp"
#include "wolf/runner/tube_audit.hpp"
#include "wolf/tube/plan_reference.hpp"
#include "wolf/tube/sliding_mode.hpp"

namespace wolf {
namespace {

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
  double infeasibility;  // of the plan the solver returned
  bool fallback;
  bool borrowed;        // planned on a widened budget share
  double nash_gap;      // largest relative Nash gap of the players; NaN when not certified
  std::string message;  // FALCON's, when the step did not converge
};

// Wall times and SCP iteration counts of the steps, for their statistics.
struct StepStatistics {
  std::vector<double> times, iterations;
  int fallbacks = 0, borrowed = 0;
  explicit StepStatistics(const std::vector<StepRecord>& steps) {
    for (const auto& s : steps) {
      times.push_back(s.wall_time_s);
      iterations.push_back(s.scp_iterations);
      fallbacks += s.fallback ? 1 : 0;
      borrowed += s.borrowed ? 1 : 0;
    }
  }
};

// The start times of the steps that flew a fallback past every flyable
// plan's look-ahead (beyond_flyable_plans).
std::vector<double> uncovered_step_times(const std::vector<StepRecord>& steps,
                                         const RecedingHorizonConfig& rh, double end_s) {
  std::vector<double> t_s;
  std::vector<bool> fallback;
  for (const StepRecord& s : steps) {
    t_s.push_back(s.t_s);
    fallback.push_back(s.fallback);
  }
  const std::vector<bool> beyond =
      beyond_flyable_plans(t_s, fallback, rh.horizon_s, rh.replan_interval_s, end_s);
  std::vector<double> uncovered;
  for (std::size_t j = 0; j < steps.size(); ++j)
    if (beyond[j]) uncovered.push_back(t_s[j]);
  return uncovered;
}

// " (in the step at t = T s, which flew a fallback; N steps so far ...)" for
// an error raised while flying the last of `steps`; empty when that step
// flew its plan.
std::string fallback_context(const std::vector<StepRecord>& steps, const RecedingHorizonConfig& rh,
                             const Game& base) {
  if (steps.empty() || !steps.back().fallback) return "";
  const std::vector<double> uncovered = uncovered_step_times(steps, rh, base.time(base.intervals));
  std::string context =
      " (in the step at t = " + format_number(steps.back().t_s) + " s, which flew a fallback";
  if (!uncovered.empty())
    context += "; " + std::to_string(uncovered.size()) +
               " steps so far (the first at t = " + format_number(uncovered.front()) +
               " s) flew past the last flyable plan's look-ahead, covered by no solved plan";
  return context + ")";
}

void write_steps(Hdf5Writer& h5, const std::vector<StepRecord>& steps,
                 std::size_t uncovered_steps) {
  const std::vector<std::string> columns = {
      "t_s",           "scp_iterations", "ipopt_iterations",  "wall_time_s", "status",
      "infeasibility", "fallback",       "nash_gap_relative", "borrowed"};
  Eigen::MatrixXd m(static_cast<Eigen::Index>(steps.size()), columns.size());
  for (std::size_t j = 0; j < steps.size(); ++j) {
    const StepRecord& s = steps[j];
    m.row(static_cast<Eigen::Index>(j)) << s.t_s, s.scp_iterations, s.ipopt_iterations,
        s.wall_time_s, static_cast<double>(s.status), s.infeasibility, s.fallback ? 1.0 : 0.0,
        s.nash_gap, s.borrowed ? 1.0 : 0.0;
  }
  const StepStatistics stats(steps);
  const std::vector<double>& times = stats.times;
  const std::vector<double>& iterations = stats.iterations;
  h5.write_matrix(output_path::kSteps, m);
  h5.set_attribute(output_path::kSteps, "columns", columns);
  h5.set_attribute(output_path::kSteps, "status_names",
                   std::vector<std::string>{"converged", "max_iterations", "failed", "infeasible"});
  h5.create_group(output_path::kSolverSummary);
  h5.set_attribute(output_path::kSolverSummary, "steps", static_cast<std::int64_t>(steps.size()));
  h5.set_attribute(output_path::kSolverSummary, "median_step_time_s", percentile(times, 0.5));
  h5.set_attribute(output_path::kSolverSummary, "p90_step_time_s", percentile(times, 0.9));
  h5.set_attribute(output_path::kSolverSummary, "median_scp_iterations",
                   percentile(iterations, 0.5));
  h5.set_attribute(output_path::kSolverSummary, "p90_scp_iterations", percentile(iterations, 0.9));
  h5.set_attribute(output_path::kSolverSummary, output_path::kStepsBeyondFlyablePlans,
                   static_cast<std::int64_t>(uncovered_steps));
}

// What the steps flew as their nominal, per agent: the knots of each step's
// plan (or fallback) up to the next replan, then the last step's end.
struct FlownNominal {
  std::vector<double> t_s;
  std::vector<Eigen::VectorXd> x, u;  // the plan's whole state; its controls per interval

  void add(const Game& game, const GameTrajectory& plan, int agent, int intervals) {
    for (int k = 0; k < intervals; ++k) {
      t_s.push_back(game.time(k));
      x.push_back(plan.X[static_cast<std::size_t>(agent)].col(k));
      u.push_back(plan.U[static_cast<std::size_t>(agent)].col(k));
    }
    end_t_s = game.time(intervals);
    end_x = plan.X[static_cast<std::size_t>(agent)].col(intervals);
  }
  // /agents/<name>/nominal (the agent's own states and controls) and, with a
  // tube model, /agents/<name>/tube (the planning states beyond them).
  void write(Hdf5Writer& h5, const BuiltAgent& agent, const TubeModel* tube) const {
    const int n = agent.model->state_dim(), m = agent.model->control_dim();
    const auto rows = static_cast<Eigen::Index>(x.size());
    Eigen::VectorXd t(rows + 1);
    Eigen::MatrixXd X(rows + 1, x.empty() ? end_x.size() : x.front().size()), U(rows, m);
    for (Eigen::Index r = 0; r < rows; ++r) {
      t(r) = t_s[static_cast<std::size_t>(r)];
      X.row(r) = x[static_cast<std::size_t>(r)].transpose();
      U.row(r) = u[static_cast<std::size_t>(r)].head(m).transpose();
    }
    t(rows) = end_t_s;
    X.row(rows) = end_x.transpose();
    const std::string base = "/agents/" + agent.name;
    h5.write_vector(base + "/nominal/t_s", t);
    write_with_columns(h5, base + "/nominal/x", X.leftCols(n), agent.model->state_layout());
    write_with_columns(h5, base + "/nominal/u", U, agent.model->control_layout());
    if (tube)
      write_with_columns(h5, base + "/tube/x", X.rightCols(X.cols() - n), tube->state_layout(), n);
  }

 private:
  double end_t_s = 0.0;
  Eigen::VectorXd end_x;
};

// One replanning step's flown laws: the plan's zero-order hold (falcon-rh) or
// each agent's sliding controller tracking it (wolf).
struct StepLaws {
  std::vector<PiecewiseConstantControl> holds;
  std::vector<std::unique_ptr<PlanTubeReference>> references;
  std::vector<std::unique_ptr<SlidingModeController>> controllers;
  std::vector<const ControlLaw*> laws;
};

StepLaws step_laws(const Game& game, const GameTrajectory& plan, const BuiltScenario& built,
                   const TubeGame* tubes) {
  StepLaws s;
  for (std::size_t i = 0; i < built.agents.size(); ++i) {
    if (!tubes) {
      s.holds.push_back(plan_law(game, plan.U[i]));
      continue;
    }
    const TubeModel& model = *tubes->models[i];
    s.references.push_back(
        std::make_unique<PlanTubeReference>(model, plan.X[i], plan.U[i], game.t0_s, game.dt_s));
    s.controllers.push_back(std::make_unique<SlidingModeController>(
        *built.agents[i].model, model.bounds().sliding_pairs(), *s.references.back()));
  }
  for (const auto& h : s.holds) s.laws.push_back(&h);
  for (const auto& c : s.controllers) s.laws.push_back(c.get());
  return s;
}

// The receding-horizon loop of falcon-rh (tubes == nullptr) and wolf.
RunReport run_horizon(const ScenarioSpec& scenario, const ConfigSpec& config,
                      const RunOptions& options, bool robust) {
  const auto start = std::chrono::steady_clock::now();
  const char* mode = robust ? "wolf" : "falcon-rh";
  // The scenario's game serves the metrics, the accounting and the truth's
  // coupled states; WOLF plans on its tube game.
  const PreparedGame nominal = prepare_game(scenario, &config);
  TubeGame tube_game;
  const PreparedGame planning =
      robust ? prepare_game(scenario, &config, &tube_game) : PreparedGame{};
  const TubeGame* tubes = robust ? &tube_game : nullptr;
  const BuiltScenario& built = nominal.built;
  const Game& base = robust ? planning.game : nominal.game;
  const RecedingHorizonConfig& rh = config.receding_horizon;
  const int replan = whole_intervals(rh.replan_interval_s, base.dt_s,
                                     "receding_horizon.replan_interval_s", config.sources);
  const int horizon =
      whole_intervals(rh.horizon_s, base.dt_s, "receding_horizon.horizon_s", config.sources);
  const GameTruthStates truth_states(nominal.games);
  RecedingHorizonSettings settings{replan, horizon, falcon_settings(config.falcon)};
  if (rh.w_init) settings.falcon.scvx.w_init = *rh.w_init;
  settings.warm_multipliers = rh.warm_multipliers;
  settings.carried_weight_fraction = rh.carried_weight_fraction;
  settings.warm_start_subproblem = rh.warm_start_subproblem;
  settings.borrow_factor = rh.borrow_factor;
  RecedingHorizonPlanner planner(base, settings);

  std::vector<Eigen::VectorXd> x_measured, coupled_values;
  for (const auto& a : built.agents) x_measured.push_back(a.x0);
  for (const CoupledState* c : truth_states.states()) coupled_values.push_back(c->initial_value());
  std::vector<double> alpha(built.agents.size(), config.wolf.alpha_initial_1_s);
  TruthResult truth, checked;  // at output.dt_s; at the accounting's finer grid
  const int check = check_subdivision(config);
  TubeAudit audit(built);
  std::vector<StepRecord> steps;
  std::vector<FlownNominal> flown(built.agents.size());
  std::vector<IterationRecord> step_iterations;  // with receding_horizon.iteration_log
  std::vector<int> step_of_iteration;
  for (const int k0 : planner.step_starts()) {
    Measurement measured;
    // Every plan starts at the measured state (and, with tubes, a fresh layer
    // around it: the error is zero there) with the cutoff frequency carried on.
    for (std::size_t i = 0; i < built.agents.size(); ++i) {
      Eigen::VectorXd x0 = x_measured[i];
      if (tubes) {
        const Eigen::VectorXd z = tubes->initial_state(static_cast<int>(i), alpha[i]);
        x0.conservativeResize(x_measured[i].size() + z.size());
        x0.tail(z.size()) = z;
      }
      measured.x0.push_back(std::move(x0));
      measured.controls_off.push_back(truth_states.shutdown_time(static_cast<int>(i))
                                          ? built.agents[i].model->control_dim()
                                          : 0);
    }
    for (const Constraint& c : base.constraints)
      measured.spent.push_back(c.timing == Constraint::Timing::kIntegral
                                   ? truth_states.spent(c, coupled_values)
                                   : std::nullopt);
    const PlannedStep step = planner.plan(k0, measured);
    const Game& game = planner.planned_game();
    const FalconResult& result = step.result;
    const GameTrajectory& plan = step.flown;
    double nash_gap = std::numeric_limits<double>::quiet_NaN();
    if (rh.step_certificate) {
      GameEvaluator evaluator(game);
      nash_gap = -std::numeric_limits<double>::infinity();
      for (const NashGap& g : nash_certificate(evaluator, plan, certificate_options(config.falcon)))
        nash_gap = std::max(nash_gap, g.relative_gap);
    }
    if (rh.iteration_log)
      for (const IterationRecord& it : step.log) {
        step_iterations.push_back(it);
        step_of_iteration.push_back(static_cast<int>(steps.size()));
      }
    steps.push_back({game.t0_s, step.scp_iterations, step.ipopt_iterations, step.solve_time_s,
                     result.status, result.final_infeasibility, step.fallback, step.borrowed,
                     nash_gap, result.message});

    const int fly_intervals = step.flown_intervals;
    for (std::size_t i = 0; i < flown.size(); ++i)
      flown[i].add(game, plan, static_cast<int>(i), fly_intervals);
    const StepLaws laws = step_laws(game, plan, built, tubes);
    std::vector<std::unique_ptr<ShutdownGate>> gates;
    TruthResult checked_segment;
    try {
      checked_segment =
          fly_segment(scenario, config, built, gated_laws(laws.laws, truth_states, gates),
                      options.seed, truth_states.states(), game.t0_s, game.time(fly_intervals),
                      x_measured, coupled_values, check);
    } catch (const RunError& e) {
      // What the planner had flown up to the failure, for a truth that ran
      // away on a stale plan.
      throw RunError(std::string(e.what()) + fallback_context(steps, rh, base));
    }
    const TruthResult segment = every_nth(checked_segment, check);
    append_truth(truth, segment);
    append_truth(checked, checked_segment);
    if (tubes) {
      audit.add_segment(laws.controllers, laws.references, tubes->models, segment, truth_states);
      for (std::size_t i = 0; i < alpha.size(); ++i)
        alpha[i] = plan.X[i](tubes->models[i]->alpha_offset(), fly_intervals);
    }
    for (std::size_t i = 0; i < x_measured.size(); ++i)
      x_measured[i] = segment.agents[i].x.bottomRows(1).transpose();
    coupled_values.clear();
    int column = 0;
    for (const CoupledState* c : truth_states.states()) {
      coupled_values.push_back(
          segment.coupled.bottomRows(1).middleCols(column, c->layout().size()).transpose());
      column += c->layout().size();
    }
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
  RunRecord record{&scenario, &config,     &built,  &truth, options.seed,
                   mode,      wall_time_s, nullptr, {}};
  const std::vector<double> uncovered = uncovered_step_times(steps, rh, base.time(base.intervals));
  std::string metrics_summary;
  record.write_metrics = [&](Hdf5Writer& h5) {
    write_steps(h5, steps, uncovered.size());
    for (std::size_t i = 0; i < flown.size(); ++i)
      flown[i].write(h5, built.agents[i], tubes ? tubes->models[i].get() : nullptr);
    if (rh.iteration_log)
      write_iteration_log(h5, output_path::kStepIterations, step_iterations, step_of_iteration);
    metrics_summary = write_run_metrics(h5, config, nominal, truth, checked, truth_states);
    if (tubes) metrics_summary += audit.write(h5, truth, config.wolf.rate_bound_rad_s);
  };
  write_run_file(options.output_path, record);
  const StepStatistics stats(steps);
  char line[512], borrowed[64] = "";
  if (stats.borrowed > 0)
    std::snprintf(borrowed, sizeof borrowed, ", %d on a borrowed budget share", stats.borrowed);
  std::snprintf(line, sizeof line,
                "%s: %zu steps (look-ahead %.1f s, replan every %.1f s), SCP iterations median "
                "%.0f, p90 %.0f, step time median %.3f s, p90 %.3f s, %d fallbacks%s\n",
                mode, steps.size(), rh.horizon_s, rh.replan_interval_s,
                percentile(stats.iterations, 0.5), percentile(stats.iterations, 0.9),
                percentile(stats.times, 0.5), percentile(stats.times, 0.9), stats.fallbacks,
                borrowed);
  std::string unconverged;
  if (!uncovered.empty()) {
    char warning[256];
    std::snprintf(warning, sizeof warning,
                  "  warning: %zu steps (the first at t = %.0f s) flew a fallback past the "
                  "look-ahead of the last flyable plan: no solved plan%s covered them\n",
                  uncovered.size(), uncovered.front(), robust ? " or tube" : "");
    unconverged += warning;
  }
  for (const StepRecord& s : steps) {
    char head[80];
    std::snprintf(head, sizeof head, "  step at t = %.0f s: %s", s.t_s, to_string(s.status));
    if (s.borrowed)
      unconverged += head + std::string(" on a budget share widened by ") +
                     format_number(rh.borrow_factor) +
                     " (the paced share was locally infeasible)\n";
    if (s.status == FalconStatus::kConverged) continue;
    unconverged += head + (": " + s.message) + (s.fallback ? " (fallback flown)" : "") + "\n";
  }
  const std::string summary = "scenario " + scenario.name + " (mode " + mode + ")\n" + line +
                              unconverged + truth_summary(built, truth) + metrics_summary +
                              "wrote " + options.output_path + "\n";
  return {summary, wall_time_s};
}

}  // namespace

RunReport run_receding_horizon(const ScenarioSpec& scenario, const ConfigSpec& config,
                               const RunOptions& options) {
  return run_horizon(scenario, config, options, /*robust=*/false);
}

RunReport run_wolf(const ScenarioSpec& scenario, const ConfigSpec& config,
                   const RunOptions& options) {
  return run_horizon(scenario, config, options, /*robust=*/true);
}

}  // namespace wolf
