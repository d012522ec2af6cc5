#include "wolf/mpc/receding_horizon.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

#include "wolf/dynamics/rk4.hpp"

namespace wolf {

double paced_budget(double left, double t0_s, double t1_s, double t_end_s) {
  return left * (t1_s - t0_s) / (t_end_s - t0_s);
}

GameTrajectory shifted_plan(const GameTrajectory& previous, int shift, const Game& game) {
  GameTrajectory z;
  const int K = game.intervals;
  for (std::size_t i = 0; i < previous.X.size(); ++i) {
    const Player& p = game.players[i];
    const Eigen::MatrixXd& U = previous.U[i];
    Eigen::MatrixXd Xs(p.model->state_dim(), K + 1), Us(U.rows(), K);
    for (int k = 0; k < K; ++k) Us.col(k) = U.col(std::min<Eigen::Index>(k + shift, U.cols() - 1));
    Rk4Discretization rk4(*p.model);
    Xs.col(0) = p.x0;
    for (int k = 0; k < K; ++k)
      rk4.step(game.time(k), game.dt_s, Xs.col(k), Us.col(k), Xs.col(k + 1));
    z.X.push_back(std::move(Xs));
    z.U.push_back(std::move(Us));
  }
  return z;
}

std::vector<int> carried_rows(const std::vector<InequalityBlock>& previous_blocks,
                              int previous_rows, const GameEvaluator& step, int shift) {
  const Game& game = step.game();
  int previous_end = 0;  // the previous step's last knot, where its terminal rows sit
  for (const InequalityBlock& b : previous_blocks) previous_end = std::max(previous_end, b.knot);
  std::vector<int> source(static_cast<std::size_t>(step.inequality_rows()), -1);
  for (const InequalityBlock& b : step.blocks()) {
    const Constraint::Timing timing =
        game.constraints[static_cast<std::size_t>(b.constraint)].timing;
    const int knot = timing == Constraint::Timing::kIntegral   ? b.knot
                     : timing == Constraint::Timing::kTerminal ? previous_end
                                                               : b.knot + shift;
    for (const InequalityBlock& o : previous_blocks)
      if (o.constraint == b.constraint && o.kind == b.kind && o.knot == knot && o.dim == b.dim &&
          o.first_row + o.dim <= previous_rows) {
        for (int r = 0; r < b.dim; ++r)
          source[static_cast<std::size_t>(b.first_row + r)] = o.first_row + r;
        break;
      }
  }
  return source;
}

PenaltyState shifted_penalty(const PenaltyState& previous,
                             const std::vector<InequalityBlock>& previous_blocks,
                             const GameEvaluator& step, int shift) {
  const Game& game = step.game();
  PenaltyState out;
  out.weight = previous.weight;
  for (int i = 0; i < game.layout.players(); ++i) {
    const int n = game.layout.n(i), K = game.intervals;
    Eigen::MatrixXd lambda = Eigen::MatrixXd::Zero(n, K);
    if (static_cast<std::size_t>(i) < previous.lambda.size()) {
      const Eigen::MatrixXd& old = previous.lambda[static_cast<std::size_t>(i)];
      if (old.rows() == n)
        for (int k = 0; k < K && k + shift < old.cols(); ++k) lambda.col(k) = old.col(k + shift);
    }
    out.lambda.push_back(std::move(lambda));
  }
  const std::vector<int> source =
      carried_rows(previous_blocks, static_cast<int>(previous.mu.size()), step, shift);
  out.mu = Eigen::VectorXd::Zero(step.inequality_rows());
  for (std::size_t r = 0; r < source.size(); ++r)
    if (source[r] >= 0) out.mu(static_cast<Eigen::Index>(r)) = previous.mu(source[r]);
  return out;
}

bool plan_is_flyable(const FalconResult& result, double eps_feas) {
  return result.status == FalconStatus::kConverged ||
         (result.status == FalconStatus::kMaxIterations && result.final_infeasibility <= eps_feas);
}

std::vector<bool> beyond_flyable_plans(const std::vector<double>& t_s,
                                       const std::vector<bool>& fallback, double horizon_s,
                                       double replan_s, double end_s) {
  if (t_s.size() != fallback.size()) throw std::invalid_argument("one fallback flag per step");
  const double tolerance = 1e-9 * std::max(1.0, std::abs(end_s));
  std::vector<bool> beyond(t_s.size(), false);
  std::optional<double> covered_until;  // the end of the last flyable plan
  for (std::size_t j = 0; j < t_s.size(); ++j) {
    if (!fallback[j]) {
      covered_until = std::min(t_s[j] + horizon_s, end_s);
      continue;
    }
    const double flown_until = std::min(t_s[j] + replan_s, end_s);
    beyond[j] = !covered_until || flown_until > *covered_until + tolerance;
  }
  return beyond;
}

RecedingHorizonPlanner::RecedingHorizonPlanner(Game base, RecedingHorizonSettings settings)
    : base_(std::move(base)), settings_(std::move(settings)) {
  if (settings_.replan_intervals < 1 || settings_.horizon_intervals < 1)
    throw std::invalid_argument("replan and look-ahead intervals must be positive");
}

std::vector<int> RecedingHorizonPlanner::step_starts() const {
  std::vector<int> starts;
  for (int k0 = 0; k0 < base_.intervals; k0 += settings_.replan_intervals) starts.push_back(k0);
  return starts;
}

int RecedingHorizonPlanner::look_ahead(int k0) const {
  return std::min(settings_.horizon_intervals, base_.intervals - k0);
}

void RecedingHorizonPlanner::set_step_parameters(Game& game, int k0, const Measurement& m,
                                                 double borrow) const {
  if (m.x0.size() != base_.players.size() || m.spent.size() != base_.constraints.size() ||
      m.controls_off.size() != base_.players.size())
    throw std::invalid_argument("a measurement of another game's size");
  // Checked before anything is set: a refused measurement leaves the game as it was.
  for (std::size_t i = 0; i < base_.players.size(); ++i)
    if (m.x0[i].size() != base_.players[i].x0.size() || m.controls_off[i] < 0 ||
        m.controls_off[i] > base_.players[i].u_lower.size())
      throw std::invalid_argument(base_.players[i].name +
                                  ": a measured state or switched-off control count of the "
                                  "wrong size");
  for (std::size_t j = 0; j < base_.constraints.size(); ++j)
    if (base_.constraints[j].timing == Constraint::Timing::kIntegral && !m.spent[j])
      throw std::logic_error("integral constraint " + base_.constraints[j].name +
                             " has no truth state");
  game.t0_s = base_.time(k0);
  for (std::size_t i = 0; i < game.players.size(); ++i) {
    const Player& whole = base_.players[i];
    Player& p = game.players[i];
    p.x0 = m.x0[i];
    p.u_lower = whole.u_lower;
    p.u_upper = whole.u_upper;
    p.u_lower.head(m.controls_off[i]).setZero();
    p.u_upper.head(m.controls_off[i]).setZero();
  }
  for (std::size_t j = 0; j < game.constraints.size(); ++j) {
    Constraint& c = game.constraints[j];
    if (c.timing != Constraint::Timing::kIntegral) continue;
    const double left = base_.constraints[j].integral_bound - *m.spent[j];
    c.integral_bound =
        std::min(left, borrow * paced_budget(left, game.t0_s, game.time(game.intervals),
                                             base_.time(base_.intervals)));
  }
}

Game RecedingHorizonPlanner::step_game(int k0, const Measurement& m, double borrow) const {
  Game game = base_;
  game.intervals = look_ahead(k0);
  set_step_parameters(game, k0, m, borrow);
  game.finalize();
  return game;
}

const Game& RecedingHorizonPlanner::planned_game() const {
  if (!game_) throw std::logic_error("no step has been planned yet");
  return *game_;
}

FalconResult RecedingHorizonPlanner::solve(const GameTrajectory& guess, PlannedStep& step) {
  const GameEvaluator& evaluator = solver_->evaluator();
  std::optional<PenaltyState> penalty;
  if (settings_.warm_multipliers && previous_penalty_) {
    penalty = shifted_penalty(*previous_penalty_, previous_blocks_, evaluator,
                              settings_.replan_intervals);
    penalty->weight =
        std::max(settings_.falcon.scvx.w_init, settings_.carried_weight_fraction * penalty->weight);
  }
  std::optional<CarriedPoint> carried;
  if (settings_.warm_start_subproblem && previous_penalty_ && previous_subproblem_.x.size() > 0)
    carried =
        CarriedPoint{&previous_subproblem_, settings_.replan_intervals,
                     carried_rows(previous_blocks_, static_cast<int>(previous_penalty_->mu.size()),
                                  evaluator, settings_.replan_intervals)};
  FalconResult result =
      solver_->solve(guess, penalty ? &*penalty : nullptr, carried ? &*carried : nullptr);
  step.scp_iterations += result.iterations;
  step.ipopt_iterations += result.ipopt_iterations;
  step.log.insert(step.log.end(), result.log.begin(), result.log.end());
  return result;
}

PlannedStep RecedingHorizonPlanner::plan(int k0, const Measurement& m) {
  const auto start = std::chrono::steady_clock::now();
  if (!game_ || game_->intervals != look_ahead(k0)) {
    solver_.reset();  // it refers to the game replaced here
    game_ = std::make_unique<Game>(base_);
    game_->intervals = look_ahead(k0);
    game_->finalize();
    solver_ = std::make_unique<FalconSolver>(*game_, settings_.falcon);
  }
  set_step_parameters(*game_, k0, m, 1.0);
  PlannedStep step;
  const GameTrajectory guess = previous_.X.empty()
                                   ? zero_control_rollout(*game_)
                                   : shifted_plan(previous_, settings_.replan_intervals, *game_);
  step.result = solve(guess, step);
  const double eps_feas = settings_.falcon.scvx.eps_feas;
  if (step.result.status == FalconStatus::kInfeasible && settings_.borrow_factor > 1.0) {
    std::vector<double> paced;
    for (const Constraint& c : game_->constraints) paced.push_back(c.integral_bound);
    set_step_parameters(*game_, k0, m, settings_.borrow_factor);
    bool widened = false;
    for (std::size_t j = 0; j < paced.size(); ++j)
      widened |= game_->constraints[j].integral_bound > paced[j];
    FalconResult again;
    if (widened) again = solve(guess, step);
    if (widened && plan_is_flyable(again, eps_feas)) {
      step.result = std::move(again);
      step.borrowed = true;
    } else {
      set_step_parameters(*game_, k0, m, 1.0);  // the paced shares the fallback flies under
    }
  }
  step.fallback = !plan_is_flyable(step.result, eps_feas);
  // Only a converged step's multipliers estimate the next step's; an
  // iterate stopped at the limit carries a penalty still being learnt.
  if (step.result.status == FalconStatus::kConverged) {
    previous_penalty_ = step.result.penalty;
    previous_blocks_ = solver_->evaluator().blocks();
    previous_subproblem_ = step.result.last_subproblem;
  } else {
    previous_penalty_.reset();
    previous_subproblem_ = NlpResult{};
  }
  step.flown = step.fallback ? guess : step.result.trajectory;
  step.solve_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  step.flown_intervals = std::min(settings_.replan_intervals, game_->intervals);
  previous_ = step.flown;
  return step;
}

}  // namespace wolf
