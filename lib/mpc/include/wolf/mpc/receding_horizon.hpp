#pragma once
// The receding-horizon planner of falcon-rh and wolf. Every
// `replan_intervals` knots the game is solved over the next
// `horizon_intervals` knots (capped at the game's end) from the measured
// state, its whole-game budgets paced, warm-started from the previous step's
// flown plan and multipliers; a step locally infeasible under its paced
// budgets is solved once more on a wider share; when no solve gives a plan
// to fly, the fallback flies. Planning only: measuring and flying are the
// caller's.
#include <memory>
#include <optional>
#include <vector>

#include "wolf/falcon/falcon_solver.hpp"
#include "wolf/game/game.hpp"

namespace wolf {

struct RecedingHorizonSettings {
  int replan_intervals = 1;   // the plan is flown this many knots before the next solve
  int horizon_intervals = 1;  // look-ahead of each solve
  FalconSettings falcon;
  // Start each step's augmented Lagrangian from the previous step's
  // multipliers (shifted_penalty) at this fraction of its final weight (not
  // below falcon.scvx.w_init), when that step converged; false: zero
  // multipliers at w_init.
  bool warm_multipliers = true;
  double carried_weight_fraction = 0.01;
  // Start each step's first convex subproblem from the previous converged
  // step's last subproblem solution, its multipliers moved back by the
  // replan interval (ConvexSubproblem::carried_point), instead of cold.
  bool warm_start_subproblem = false;
  // A step found locally infeasible under a paced whole-game budget is solved
  // once more with that budget's share times this factor (at most what is
  // left): the pace is a planning device, the budget is the game's. 1: never.
  double borrow_factor = 2.0;
};

// What the truth tells a step.
struct Measurement {
  // Each player's initial state of the step (with any planning states, such
  // as WOLF's tube states, appended).
  std::vector<Eigen::VectorXd> x0;
  // Per constraint of the game: how much of an integral constraint the truth
  // has spent so far (none for the other timings).
  std::vector<std::optional<double>> spent;
  // Per player: how many of its leading controls (its own, before any
  // planning controls appended) a truth event has switched off; they are
  // held at zero, the player drifts and the others plan against that.
  std::vector<int> controls_off;
};

// The share of a whole-game budget with `left` unspent at t0_s that a plan
// over [t0_s, t1_s] may spend, the game ending at t_end_s. A plan that
// spends exactly its share leaves the next step the same rate, so the budget
// never runs dry while a turned-away rate below it exists; the last
// look-ahead may spend all that is left.
double paced_budget(double left, double t0_s, double t1_s, double t_end_s);

// The warm start of a step: the previous plan's controls shifted by `shift`
// knots (the last one held beyond its end), rolled out from the step's
// initial states through the game's RK4 map, so that it is dynamically
// feasible.
GameTrajectory shifted_plan(const GameTrajectory& previous, int shift, const Game& game);

// The augmented Lagrangian a step starts from, carried over from the
// previous step's: each dynamics multiplier and each inequality row's moved
// back by `shift` knots (the step's row at knot k is the previous step's at
// k + shift; an integral or terminal row is its own), zero where the
// previous step had none, and the previous step's weight. A budget binding
// at every step is then not relearnt from zero multipliers each time.
PenaltyState shifted_penalty(const PenaltyState& previous,
                             const std::vector<InequalityBlock>& previous_blocks,
                             const GameEvaluator& step, int shift);

// For each inequality row of the step, the previous step's row it continues
// (the same constraint `shift` knots later; an integral or terminal row its
// own), -1 where there is none; `previous_rows` is the previous step's row
// count.
std::vector<int> carried_rows(const std::vector<InequalityBlock>& previous_blocks,
                              int previous_rows, const GameEvaluator& step, int shift);

// The fallback policy: a step flies its plan when FALCON converged, or
// stopped at the iteration limit on an iterate that meets the dynamics and
// every (tightened) constraint to eps_feas. Otherwise (failed, infeasible, or
// an infeasible last iterate) it flies the warm start: the previous plan
// shifted and rolled out from the measured state, at the first step the
// zero-control rollout.
bool plan_is_flyable(const FalconResult& result, double eps_feas);

// Per step, whether it flew a fallback past every flyable plan's look-ahead:
// a fallback repeats the last flyable plan, shifted, which that plan covers
// only up to its own end (its start plus the look-ahead, capped at end_s);
// flown beyond it, or before any step was flyable, it follows no plan FALCON
// solved (in WOLF mode no tube either). Steps start at t_s and fly
// replan_s (the last one up to end_s).
std::vector<bool> beyond_flyable_plans(const std::vector<double>& t_s,
                                       const std::vector<bool>& fallback, double horizon_s,
                                       double replan_s, double end_s);

struct PlannedStep {
  FalconResult result;
  GameTrajectory flown;  // the plan, or the fallback
  bool fallback = false;
  // The plan was found with a budget share widened by borrow_factor after
  // the paced one proved locally infeasible.
  bool borrowed = false;
  // SCP and Ipopt iterations of every solve of the step (two when it
  // borrowed or tried to), and their iteration logs in order.
  int scp_iterations = 0, ipopt_iterations = 0;
  std::vector<IterationRecord> log;
  double solve_time_s = 0.0;  // setting the step's game, solving, deciding
  int flown_intervals = 0;    // knots flown before the next step
};

class RecedingHorizonPlanner {
 public:
  // `base`: the whole game (its t0, intervals and integral bounds).
  RecedingHorizonPlanner(Game base, RecedingHorizonSettings settings);

  // The first knot of every step: 0, replan, 2 replan, ... before the end.
  std::vector<int> step_starts() const;
  // The step's game at knot k0 for the measurement, each paced budget share
  // times `borrow` (at most what is left); throws std::logic_error for an
  // integral constraint without its spent amount.
  Game step_game(int k0, const Measurement& measurement, double borrow = 1.0) const;
  // Solves the step at knot k0, warm-started from the last step's flown plan,
  // and keeps its flown plan for the next step.
  PlannedStep plan(int k0, const Measurement& measurement);
  // The game the last plan() solved (start time, look-ahead, initial states,
  // the budget shares its plan was found with), as step_game gives it;
  // valid until the next plan().
  const Game& planned_game() const;

  const Game& base() const { return base_; }
  const RecedingHorizonSettings& settings() const { return settings_; }

 private:
  int look_ahead(int k0) const;
  // Sets the parameters of the step at knot k0 on `game` (a copy of the base
  // with the step's look-ahead): start time, initial states, switched-off
  // controls and budget shares.
  void set_step_parameters(Game& game, int k0, const Measurement& measurement, double borrow) const;
  // One solve of the step game from `guess`, with the carried multipliers
  // when there are any; counts its iterations in `step`.
  FalconResult solve(const GameTrajectory& guess, PlannedStep& step);

  Game base_;
  RecedingHorizonSettings settings_;
  // The step game and its solver (evaluator, convex subproblem, Ipopt
  // problem, sparsity patterns and workspaces), built for one look-ahead
  // length and reused while it lasts: rebuilt only where the game's end
  // shortens the look-ahead. game_ sits behind a pointer because solver_
  // refers to it.
  std::unique_ptr<Game> game_;
  std::unique_ptr<FalconSolver> solver_;

  GameTrajectory previous_;  // the last flown plan; empty before the first step
  // The last step's augmented Lagrangian and its rows when it converged;
  // none before the first step and after one that did not.
  std::optional<PenaltyState> previous_penalty_;
  std::vector<InequalityBlock> previous_blocks_;
  NlpResult previous_subproblem_;  // that step's last subproblem solution
};

}  // namespace wolf
