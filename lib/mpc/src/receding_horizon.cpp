#include "wolf/mpc/receding_horizon.hpp"

#include <algorithm>
#include <chrono>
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

bool plan_is_flyable(const FalconResult& result, double eps_feas) {
  return result.status == FalconStatus::kConverged ||
         (result.status == FalconStatus::kMaxIterations && result.final_infeasibility <= eps_feas);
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

Game RecedingHorizonPlanner::step_game(int k0, const Measurement& m) const {
  if (m.x0.size() != base_.players.size() || m.spent.size() != base_.constraints.size() ||
      m.controls_off.size() != base_.players.size())
    throw std::invalid_argument("a measurement of another game's size");
  Game game = base_;
  game.t0_s = base_.time(k0);
  game.intervals = std::min(settings_.horizon_intervals, base_.intervals - k0);
  for (std::size_t i = 0; i < game.players.size(); ++i) {
    Player& p = game.players[i];
    p.x0 = m.x0[i];
    p.u_lower.head(m.controls_off[i]).setZero();
    p.u_upper.head(m.controls_off[i]).setZero();
  }
  for (std::size_t j = 0; j < game.constraints.size(); ++j) {
    Constraint& c = game.constraints[j];
    if (c.timing != Constraint::Timing::kIntegral) continue;
    if (!m.spent[j])
      throw std::logic_error("integral constraint " + c.name + " has no truth state");
    c.integral_bound = paced_budget(c.integral_bound - *m.spent[j], game.t0_s,
                                    game.time(game.intervals), base_.time(base_.intervals));
  }
  game.finalize();
  return game;
}

PlannedStep RecedingHorizonPlanner::plan(int k0, const Measurement& m) {
  const auto start = std::chrono::steady_clock::now();
  PlannedStep step;
  step.game = step_game(k0, m);
  const GameTrajectory guess = previous_.X.empty()
                                   ? zero_control_rollout(step.game)
                                   : shifted_plan(previous_, settings_.replan_intervals, step.game);
  FalconSolver solver(step.game, settings_.falcon);
  step.result = solver.solve(guess);
  step.fallback = !plan_is_flyable(step.result, settings_.falcon.scvx.eps_feas);
  step.flown = step.fallback ? guess : step.result.trajectory;
  step.solve_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  step.flown_intervals = std::min(settings_.replan_intervals, step.game.intervals);
  previous_ = step.flown;
  return step;
}

}  // namespace wolf
