// The receding-horizon planner's units (lib/mpc): budget pacing, the shifted
// warm start, the fallback policy, each step's game and the plan-or-fallback
// decision on a small game.
#include <gtest/gtest.h>

#include <stdexcept>

#include "../support/lq_games.hpp"
#include "wolf/dynamics/rk4.hpp"
#include "wolf/falcon/convex_subproblem.hpp"
#include "wolf/game/autodiff_terms.hpp"
#include "wolf/mpc/receding_horizon.hpp"

namespace wolf {
namespace {

// A double integrator per player (1-D: state [p, v], control a) pulled to
// p = 1, K knots of 0.5 s, with an integral budget on the first player's
// integral of (a^2 + floor) dt: any plan spends at least `floor` per second.
struct AccelerationSquared {
  static constexpr int kDim = 1;
  int u;
  double floor = 0.0;
  template <class T>
  void operator()(double, const Eigen::Matrix<T, Eigen::Dynamic, 1>& w,
                  Eigen::Matrix<T, Eigen::Dynamic, 1>& c) const {
    c(0) = w(u) * w(u) + floor;
  }
  std::vector<int> inputs() const { return {u}; }
};

// The first player's position p_0 <= 2 at every knot.
struct PositionCap {
  static constexpr int kDim = 1;
  int p;
  template <class T>
  void operator()(double, const Eigen::Matrix<T, Eigen::Dynamic, 1>& w,
                  Eigen::Matrix<T, Eigen::Dynamic, 1>& c) const {
    c(0) = w(p) - 2.0;
  }
  std::vector<int> inputs() const { return {p}; }
};

Game budget_game(int K, double budget, double floor_per_s = 0.0) {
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
      AccelerationSquared{game.layout.w_u_offset(0), floor_per_s});
  c.owner = 0;
  c.timing = Constraint::Timing::kIntegral;
  c.integral_bound = budget;
  game.constraints.push_back(c);
  game.finalize();
  return game;
}

// budget_game over 4 knots with the first player's position capped at every
// knot: an integral row and per-knot rows.
Game capped_budget_game() {
  Game game = budget_game(4, 2.0);
  Constraint cap;
  cap.name = "position_cap";
  cap.function =
      std::make_shared<AutoDiffConstraint<PositionCap>>(PositionCap{game.layout.x_offset(0)});
  game.constraints.push_back(cap);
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

// Look-ahead 30 s, replans every 10 s, the game ends at 75 s: the flyable plan
// at 10 s covers up to 40 s, so of the fallbacks at 20, 30 and 40 s the first
// two fly inside it and the third beyond it; after the flyable plan at 50 s
// (covering up to the end, 75 s) the fallbacks at 60 and 70 s stay inside.
// Before any flyable plan (0 s) nothing covers a fallback.
TEST(FallbackPolicy, FallbacksPastTheLastFlyablePlansLookAheadAreFlaggedAsUncovered) {
  const std::vector<double> t_s = {0, 10, 20, 30, 40, 50, 60, 70};
  const std::vector<bool> fallback = {true, false, true, true, true, false, true, true};
  const std::vector<bool> expected = {true, false, false, false, true, false, false, false};
  EXPECT_EQ(beyond_flyable_plans(t_s, fallback, 30.0, 10.0, 75.0), expected);
  // The same steps with a game ending at 85 s: the plan at 50 s covers up to
  // 80 s, and the step at 70 s flies to 80 s, still inside it.
  EXPECT_EQ(beyond_flyable_plans(t_s, fallback, 30.0, 10.0, 85.0), expected);
  // A look-ahead of one replan interval covers no fallback at all.
  EXPECT_EQ(beyond_flyable_plans(t_s, fallback, 10.0, 10.0, 75.0), fallback);
  EXPECT_THROW(beyond_flyable_plans(t_s, {true}, 30.0, 10.0, 75.0), std::invalid_argument);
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

TEST(RecedingHorizonPlanner, ReusesOneStepGameWhileTheLookAheadLastsAndSetsEachStepsParameters) {
  const Game base = budget_game(8, 3.0);
  RecedingHorizonSettings settings{2, 4, FalconSettings{}};
  settings.falcon.scvx.max_iterations = 200;
  RecedingHorizonPlanner planner(base, settings);
  EXPECT_THROW(planner.planned_game(), std::logic_error);
  Measurement m = at_rest(base, 0.0);
  m.controls_off[1] = 1;  // switched off at the first step, on again after it
  const Game* first = nullptr;
  for (const int k0 : planner.step_starts()) {
    const PlannedStep step = planner.plan(k0, m);
    const Game& g = planner.planned_game();
    if (!first) first = &g;
    // Built once for the 4-knot look-ahead; rebuilt only for the last step's
    // 2 knots, where the game ends.
    EXPECT_EQ(&g == first, k0 < 6) << "step at knot " << k0;
    // Its parameters are the step's, as a freshly built step game has them.
    const Game fresh = planner.step_game(k0, m);
    EXPECT_EQ(g.intervals, fresh.intervals);
    EXPECT_EQ(g.t0_s, fresh.t0_s);
    EXPECT_EQ(g.constraints[0].integral_bound, fresh.constraints[0].integral_bound);
    for (std::size_t i = 0; i < 2; ++i) {
      EXPECT_EQ(g.players[i].x0, fresh.players[i].x0);
      EXPECT_EQ(g.players[i].u_lower, fresh.players[i].u_lower);
      EXPECT_EQ(g.players[i].u_upper, fresh.players[i].u_upper);
    }
    EXPECT_EQ(g.players[1].u_upper(0) == 0.0, k0 == 0) << "step at knot " << k0;
    ASSERT_FALSE(step.fallback) << step.result.message;
    m.x0 = {step.flown.X[0].col(2), step.flown.X[1].col(2)};
    m.controls_off[1] = 0;
    *m.spent[0] += 0.2;
  }
  EXPECT_THROW(planner.plan(0, at_rest(base, std::nullopt)), std::logic_error);
  Measurement wrong = at_rest(base, 0.0);
  wrong.x0[0] = Eigen::Vector3d::Zero();
  EXPECT_THROW(planner.plan(0, wrong), std::invalid_argument);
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

TEST(ShiftedPenalty, MovesEachMultiplierBackByTheShiftAndKeepsTheIntegralRow) {
  const Game game = capped_budget_game();
  const GameEvaluator evaluator(game);
  PenaltyState previous;
  previous.weight = 3e6;
  for (int i = 0; i < 2; ++i) {
    Eigen::MatrixXd lambda(2, 4);
    for (int k = 0; k < 4; ++k) lambda.col(k).setConstant(10.0 * i + k + 1.0);
    previous.lambda.push_back(lambda);
  }
  previous.mu = Eigen::VectorXd::Zero(evaluator.inequality_rows());
  for (const InequalityBlock& b : evaluator.blocks())
    previous.mu(b.first_row) = b.kind == InequalityBlock::Kind::kIntegral ? 7.0 : 100.0 + b.knot;

  const PenaltyState shifted = shifted_penalty(previous, evaluator.blocks(), evaluator, 1);
  EXPECT_EQ(shifted.weight, 3e6);
  for (int i = 0; i < 2; ++i) {
    for (int k = 0; k < 3; ++k)  // the step's interval k is the previous step's k + 1
      EXPECT_EQ(shifted.lambda[i].col(k), previous.lambda[i].col(k + 1)) << i << " " << k;
    EXPECT_TRUE(shifted.lambda[i].col(3).isZero());  // new: no previous multiplier
  }
  int checked = 0;
  for (const InequalityBlock& b : evaluator.blocks()) {
    const double mu = shifted.mu(b.first_row);
    if (b.kind == InequalityBlock::Kind::kIntegral) {
      EXPECT_EQ(mu, 7.0);
    } else {
      EXPECT_EQ(mu, b.knot < 4 ? 100.0 + b.knot + 1 : 0.0) << "knot " << b.knot;
    }
    ++checked;
  }
  EXPECT_EQ(checked, 5);  // the integral row and the cap at knots 1..4
}

TEST(CarriedPoint, MovesEveryPerKnotMultiplierBackByTheShiftAndStartsAtTheReference) {
  const Game game = capped_budget_game();
  GameEvaluator evaluator(game);
  ConvexSubproblem sub(evaluator);
  PenaltyState penalty;
  penalty.lambda.assign(2, Eigen::MatrixXd::Zero(2, 4));
  penalty.mu = Eigen::VectorXd::Zero(evaluator.inequality_rows());
  sub.set_penalty(penalty);
  ASSERT_TRUE(sub.linearize(zero_control_rollout(game)));
  // The documented layout: per player [x_k, u_k, xi_k] for k < 4 (stride 5),
  // then x_4; then one slack per inequality row. Rows: the dynamics (2 per
  // knot and player), then the inequality rows (integral, cap at knots 1-4).
  const int n_var = sub.variable_count(), n_con = sub.constraint_count();
  ASSERT_EQ(n_var, 2 * 22 + 5);
  ASSERT_EQ(n_con, 2 * 8 + 5);
  auto x_var = [](int i, int k) { return 22 * i + 5 * k; };
  NlpResult previous;
  previous.x = Eigen::VectorXd::Constant(n_var, 9.0);
  previous.z_lower = Eigen::VectorXd::LinSpaced(n_var, 1.0, n_var);  // entry j: j + 1
  previous.z_upper = previous.z_lower.array() + 1000.0;
  previous.lambda = Eigen::VectorXd::LinSpaced(n_con, 1.0, n_con);
  const std::vector<int> source =
      carried_rows(evaluator.blocks(), evaluator.inequality_rows(), evaluator, 1);
  const std::optional<NlpResult> p = sub.carried_point(previous, 1, source);
  ASSERT_TRUE(p.has_value());

  Eigen::VectorXd reference(n_var);
  sub.initial_point(reference);
  EXPECT_EQ(p->x, reference);
  for (int i = 0; i < 2; ++i) {
    for (int k = 0; k < 4; ++k) {
      const int to = x_var(i, k), from = x_var(i, k + 1);
      EXPECT_EQ(p->z_lower.segment(to, 2), previous.z_lower.segment(from, 2)) << i << " " << k;
      EXPECT_EQ(p->z_upper.segment(to, 2), previous.z_upper.segment(from, 2)) << i << " " << k;
      const bool planned = k + 1 < 4;  // u and xi of knot k + 1 exist
      EXPECT_EQ(p->z_lower.segment(to + 2, 3),
                planned ? previous.z_lower.segment(from + 2, 3).eval() : Eigen::VectorXd::Zero(3))
          << i << " " << k;
      EXPECT_EQ(p->lambda.segment(8 * i + 2 * k, 2),
                planned ? previous.lambda.segment(8 * i + 2 * (k + 1), 2).eval()
                        : Eigen::VectorXd::Zero(2))
          << i << " " << k;
    }
    EXPECT_TRUE(p->z_lower.segment(x_var(i, 4), 2).isZero());  // the new last knot
  }
  int checked = 0;
  for (const InequalityBlock& b : evaluator.blocks()) {
    const int r = b.first_row;
    const int from = b.kind == InequalityBlock::Kind::kIntegral ? r : (b.knot < 4 ? r + 1 : -1);
    ASSERT_EQ(source[static_cast<std::size_t>(r)], from) << "knot " << b.knot;
    EXPECT_EQ(p->lambda(16 + r), from < 0 ? 0.0 : previous.lambda(16 + from));
    EXPECT_EQ(p->z_lower(44 + r), from < 0 ? 0.0 : previous.z_lower(44 + from));
    ++checked;
  }
  EXPECT_EQ(checked, 5);

  NlpResult other = previous;
  other.lambda.conservativeResize(n_con - 1);
  EXPECT_FALSE(sub.carried_point(other, 1, source).has_value());
}

TEST(RecedingHorizonPlanner, AStepStartedFromTheCarriedPointFindsTheColdStepsPlan) {
  const Game base = budget_game(8, 3.0);
  RecedingHorizonSettings settings{2, 4, FalconSettings{}};
  settings.falcon.scvx.max_iterations = 200;
  settings.falcon.scvx.eps_opt = 1e-9;
  settings.falcon.scvx.eps_feas = 1e-9;
  std::vector<PlannedStep> steps[2];
  for (const bool carry : {false, true}) {
    settings.warm_start_subproblem = carry;
    RecedingHorizonPlanner planner(base, settings);
    Measurement m = at_rest(base, 0.0);
    for (int k0 : {0, 2, 4}) {
      PlannedStep step = planner.plan(k0, m);
      ASSERT_EQ(step.result.status, FalconStatus::kConverged) << step.result.message;
      m.x0 = {step.flown.X[0].col(2), step.flown.X[1].col(2)};
      *m.spent[0] += 0.1;
      steps[carry].push_back(std::move(step));
    }
  }
  for (std::size_t s = 0; s < 3; ++s)
    for (int i = 0; i < 2; ++i)
      EXPECT_LT((steps[1][s].flown.U[i] - steps[0][s].flown.U[i]).cwiseAbs().maxCoeff(), 1e-6)
          << "step " << s << " player " << i;
  // The first step has nothing to carry: the same solve.
  EXPECT_EQ(steps[1][0].ipopt_iterations, steps[0][0].ipopt_iterations);
  // The later steps' first subproblems do start from the carried point (a
  // cold start there takes 17 and 12 Ipopt iterations, the carried one 13
  // and 3): were it refused, they would repeat the cold solves exactly.
  for (std::size_t s = 1; s < 3; ++s)
    EXPECT_LT(steps[1][s].log.front().ipopt_iterations, steps[0][s].log.front().ipopt_iterations)
        << "step " << s;
}

TEST(RecedingHorizonPlanner, CarriesTheMultipliersAndBorrowsAShareBelowWhatAnyPlanSpends) {
  // a^2 + 1 per second: any 2 s look-ahead spends at least 2, while 3 left
  // over the 4 s game pace the first one at 1.5.
  const Game base = budget_game(8, 3.0, 1.0);
  RecedingHorizonSettings settings{2, 4, FalconSettings{}};
  settings.falcon.scvx.max_iterations = 200;
  settings.borrow_factor = 1.0;
  RecedingHorizonPlanner strict(base, settings);
  const PlannedStep paced = strict.plan(0, at_rest(base, 0.0));
  EXPECT_EQ(paced.result.status, FalconStatus::kInfeasible) << paced.result.message;
  EXPECT_LT(paced.scp_iterations, settings.falcon.scvx.max_iterations);
  EXPECT_TRUE(paced.fallback);
  EXPECT_FALSE(paced.borrowed);

  settings.borrow_factor = 2.0;
  RecedingHorizonPlanner borrowing(base, settings);
  const PlannedStep first = borrowing.plan(0, at_rest(base, 0.0));
  ASSERT_EQ(first.result.status, FalconStatus::kConverged) << first.result.message;
  EXPECT_TRUE(first.borrowed);
  EXPECT_FALSE(first.fallback);
  EXPECT_DOUBLE_EQ(borrowing.planned_game().constraints[0].integral_bound,
                   3.0);  // min(3 left, 2 x 1.5)
  // Both solves are counted and logged.
  EXPECT_GT(first.scp_iterations, first.result.iterations);
  EXPECT_EQ(static_cast<int>(first.log.size()), first.scp_iterations);

  // The next step starts from the first one's multipliers: its budget row's
  // is already positive at its first iteration, where a cold start has none.
  Measurement next = at_rest(base, 1.0);
  next.x0 = {first.flown.X[0].col(2), first.flown.X[1].col(2)};
  const PlannedStep warm = borrowing.plan(2, next);
  settings.warm_multipliers = false;
  RecedingHorizonPlanner cold_planner(base, settings);
  cold_planner.plan(0, at_rest(base, 0.0));
  const PlannedStep cold = cold_planner.plan(2, next);
  ASSERT_EQ(warm.result.status, FalconStatus::kConverged) << warm.result.message;
  ASSERT_EQ(cold.result.status, FalconStatus::kConverged) << cold.result.message;
  EXPECT_GT(warm.log.front().merit, cold.log.front().merit);  // the carried mu' h+ term
  EXPECT_DOUBLE_EQ(warm.log.front().penalty_weight,
                   std::max(settings.falcon.scvx.w_init,
                            settings.carried_weight_fraction * first.result.penalty.weight));
  EXPECT_DOUBLE_EQ(cold.log.front().penalty_weight, settings.falcon.scvx.w_init);
}

}  // namespace
}  // namespace wolf
