// The receding-horizon planner's units (lib/mpc): budget pacing, the shifted
// warm start, the fallback policy, each step's game and the plan-or-fallback
// decision on a small game.
#include <gtest/gtest.h>

#include <stdexcept>

#include "../support/lq_games.hpp"
#include "wolf/dynamics/rk4.hpp"
#include "wolf/game/autodiff_terms.hpp"
#include "wolf/mpc/receding_horizon.hpp"

namespace wolf {
namespace {

// A double integrator per player (1-D: state [p, v], control a) pulled to
// p = 1, K knots of 0.5 s, with an integral budget on the first player's
// integral of a^2 dt.
struct AccelerationSquared {
  static constexpr int kDim = 1;
  int u;
  template <class T>
  void operator()(double, const Eigen::Matrix<T, Eigen::Dynamic, 1>& w,
                  Eigen::Matrix<T, Eigen::Dynamic, 1>& c) const {
    c(0) = w(u) * w(u);
  }
  std::vector<int> inputs() const { return {u}; }
};

Game budget_game(int K, double budget) {
  Eigen::MatrixXd A(2, 2), B(2, 1);
  A << 0, 1, 0, 0;
  B << 0, 1;
  std::vector<test::LqPlayer> players(2);
  for (int i = 0; i < 2; ++i) {
    auto& p = players[static_cast<std::size_t>(i)];
    p.A = A;
    p.B = B;
    p.Q = Eigen::MatrixXd::Zero(4, 4);
    p.Q(2 * i, 2 * i) = 1.0;
    p.R = Eigen::MatrixXd::Identity(1, 1) * 0.1;
    p.Qf = p.Q;
    p.x0 = Eigen::Vector2d::Zero();
    p.x_ref = Eigen::VectorXd::Zero(4);
    p.x_ref(2 * i) = 1.0;
  }
  Game game = test::make_lq_game(players, K, 0.5);
  Constraint c;
  c.name = "effort";
  c.function = std::make_shared<AutoDiffConstraint<AccelerationSquared>>(
      AccelerationSquared{game.layout.w_u_offset(0)});
  c.owner = 0;
  c.timing = Constraint::Timing::kIntegral;
  c.integral_bound = budget;
  game.constraints.push_back(c);
  game.finalize();
  return game;
}

Measurement at_rest(const Game& game, std::optional<double> spent) {
  Measurement m;
  for (const Player& p : game.players) {
    m.x0.push_back(Eigen::VectorXd::Zero(p.model->state_dim()));
    m.controls_off.push_back(0);
  }
  m.spent = {spent};
  return m;
}

TEST(PacedBudget, ShareOfWhatIsLeftAndTheSameRateAfterSpendingIt) {
  // 1.0 left at 10 s of a 100 s game: a 30 s look-ahead may spend 1/3.
  EXPECT_DOUBLE_EQ(paced_budget(1.0, 10.0, 40.0, 100.0), 1.0 / 3.0);
  // Spending the share of the first 10 s leaves the same rate for the rest.
  const double share = paced_budget(0.9, 10.0, 20.0, 100.0);
  EXPECT_NEAR((0.9 - share) / (100.0 - 20.0), 0.9 / (100.0 - 10.0), 1e-15);
  // The last look-ahead may spend all that is left.
  EXPECT_DOUBLE_EQ(paced_budget(0.25, 70.0, 100.0, 100.0), 0.25);
}

TEST(ShiftedPlan, ShiftsTheControlsHoldsTheLastAndIsDynamicallyFeasible) {
  const Game base = budget_game(6, 10.0);
  GameTrajectory previous = zero_control_rollout(base);
  for (auto& U : previous.U) U.row(0).setLinSpaced(1.0, 6.0);  // 1, 2, ..., 6
  Game step = base;
  step.players[0].x0 = Eigen::Vector2d(0.3, -0.2);
  const GameTrajectory z = shifted_plan(previous, 2, step);
  ASSERT_EQ(z.U[0].cols(), 6);
  const Eigen::RowVectorXd expected = (Eigen::RowVectorXd(6) << 3, 4, 5, 6, 6, 6).finished();
  EXPECT_EQ(z.U[0], expected);
  EXPECT_EQ(z.X[0].col(0), step.players[0].x0);
  Rk4Discretization rk4(*step.players[0].model);
  Eigen::VectorXd next(2);
  for (int k = 0; k < 6; ++k) {
    rk4.step(step.time(k), step.dt_s, z.X[0].col(k), z.U[0].col(k), next);
    EXPECT_LT((next - z.X[0].col(k + 1)).norm(), 1e-14) << k;
  }
}

TEST(FallbackPolicy, FliesConvergedPlansAndFeasibleIteratesAtTheLimitOnly) {
  FalconResult r;
  r.status = FalconStatus::kConverged;
  r.final_infeasibility = 1.0;  // converged is trusted as such
  EXPECT_TRUE(plan_is_flyable(r, 1e-5));
  r.status = FalconStatus::kMaxIterations;
  r.final_infeasibility = 1e-5;
  EXPECT_TRUE(plan_is_flyable(r, 1e-5));
  r.final_infeasibility = 1.1e-5;
  EXPECT_FALSE(plan_is_flyable(r, 1e-5));
  r.final_infeasibility = 0.0;
  for (const FalconStatus s : {FalconStatus::kFailed, FalconStatus::kInfeasible}) {
    r.status = s;
    EXPECT_FALSE(plan_is_flyable(r, 1e-5));
  }
}

TEST(RecedingHorizonPlanner, StepGamesStartAtTheMeasurementWithPacedBudgets) {
  const Game base = budget_game(10, 2.0);
  const RecedingHorizonPlanner planner(base, {3, 4, FalconSettings{}});
  EXPECT_EQ(planner.step_starts(), (std::vector<int>{0, 3, 6, 9}));
  Measurement m = at_rest(base, 0.5);
  m.x0[1] = Eigen::Vector2d(0.4, 0.1);
  m.controls_off[1] = 1;
  const Game g = planner.step_game(3, m);
  EXPECT_DOUBLE_EQ(g.t0_s, 1.5);
  EXPECT_EQ(g.intervals, 4);
  EXPECT_EQ(g.players[1].x0, m.x0[1]);
  EXPECT_EQ(g.players[1].u_lower(0), 0.0);  // switched off: held at zero
  EXPECT_EQ(g.players[1].u_upper(0), 0.0);
  EXPECT_TRUE(std::isinf(g.players[0].u_upper(0)));
  // 1.5 left at 1.5 s of a 5 s game, look-ahead to 3.5 s: 1.5 * 2 / 3.5.
  EXPECT_DOUBLE_EQ(g.constraints[0].integral_bound, 1.5 * 2.0 / 3.5);
  // The last step's look-ahead is capped at the game's end.
  EXPECT_EQ(planner.step_game(9, m).intervals, 1);
  EXPECT_THROW(planner.step_game(0, at_rest(base, std::nullopt)), std::logic_error);
}

TEST(RecedingHorizonPlanner, FliesTheFallbackWhenTheSolveGivesNoPlan) {
  const Game base = budget_game(8, 0.05);
  RecedingHorizonSettings settings{2, 4, FalconSettings{}};
  settings.falcon.scvx.max_iterations = 1;  // stops before the budget is met
  RecedingHorizonPlanner stalled(base, settings);
  const PlannedStep first = stalled.plan(0, at_rest(base, 0.0));
  ASSERT_NE(first.result.status, FalconStatus::kConverged);
  ASSERT_GT(first.result.final_infeasibility, settings.falcon.scvx.eps_feas);
  EXPECT_TRUE(first.fallback);
  // At the first step the fallback is the zero-control rollout.
  EXPECT_EQ(first.flown.U[0], Eigen::MatrixXd::Zero(1, 4));
  EXPECT_EQ(first.flown_intervals, 2);

  settings.falcon.scvx.max_iterations = 200;
  RecedingHorizonPlanner converging(base, settings);
  const PlannedStep planned = converging.plan(0, at_rest(base, 0.0));
  ASSERT_EQ(planned.result.status, FalconStatus::kConverged) << planned.result.message;
  EXPECT_FALSE(planned.fallback);
  EXPECT_EQ(planned.flown.U[0], planned.result.trajectory.U[0]);
  EXPECT_GT(planned.flown.U[0].cwiseAbs().maxCoeff(), 0.0);
}

}  // namespace
}  // namespace wolf
