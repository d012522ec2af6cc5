// FALCON on LQ games with a known answer: the open-loop Nash equilibrium of
// the stacked KKT system (tests/support/lq_games.hpp), matched to 1e-6
// relative; and the Nash certificate finds no unilateral improvement.
#include <gtest/gtest.h>

#include "../support/lq_games.hpp"
#include "wolf/falcon/best_response_iteration.hpp"
#include "wolf/falcon/falcon_solver.hpp"
#include "wolf/falcon/nash_certificate.hpp"

namespace wolf {
namespace {

FalconSettings tight_settings() {
  FalconSettings s;
  s.scvx.eps_opt = 1e-12;
  s.scvx.eps_feas = 1e-9;
  s.scvx.max_iterations = 200;
  s.ipopt.tol = 1e-11;
  return s;
}

Eigen::MatrixXd d(std::initializer_list<double> diag) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(diag.size()));
  Eigen::Index i = 0;
  for (double x : diag) v(i++) = x;
  return v.asDiagonal();
}

// Joint controls of a FALCON trajectory (nu x K).
Eigen::MatrixXd joint_controls(const GameTrajectory& z) {
  int nu = 0;
  for (const auto& U : z.U) nu += U.rows();
  Eigen::MatrixXd U(nu, z.U[0].cols());
  int r = 0;
  for (const auto& Ui : z.U) {
    U.middleRows(r, Ui.rows()) = Ui;
    r += Ui.rows();
  }
  return U;
}

// The Nash certificate: no player improves by more than 1e-6 (relative).
void expect_no_unilateral_improvement(const Game& game, const GameTrajectory& z) {
  GameEvaluator ev(game);
  IpoptOptions cert;
  cert.tol = 1e-10;
  for (const NashGap& g : nash_certificate(ev, z, cert)) {
    EXPECT_TRUE(succeeded(g.status)) << g.player << ": " << to_string(g.status);
    EXPECT_LT(std::abs(g.relative_gap), 1e-6) << g.player;
  }
}

void expect_nash(const std::vector<test::LqPlayer>& players, int K, double dt) {
  const Game game = test::make_lq_game(players, K, dt);
  FalconSolver solver(game, tight_settings());
  const FalconResult r = solver.solve(zero_control_rollout(game));
  ASSERT_EQ(r.status, FalconStatus::kConverged) << r.message << " after " << r.iterations;
  const Eigen::MatrixXd U_ref = test::lq_nash_controls(players, K, dt);
  const Eigen::MatrixXd U = joint_controls(r.trajectory);
  EXPECT_LT((U - U_ref).norm(), 1e-6 * U_ref.norm()) << "FALCON\n" << U << "\nreference\n" << U_ref;
  EXPECT_LT(r.final_infeasibility, 1e-8);

  expect_no_unilateral_improvement(game, r.trajectory);
}

// Player 0 chases player 1 (double integrators in 1-D); player 1 heads to 3.
std::vector<test::LqPlayer> pursuit() {
  Eigen::MatrixXd A(2, 2), B(2, 1);
  A << 0, 1, 0, 0;
  B << 0, 1;
  test::LqPlayer p0{A,
                    B,
                    Eigen::MatrixXd::Zero(4, 4),
                    d({0.5}),
                    Eigen::MatrixXd::Zero(4, 4),
                    Eigen::Vector2d(0.0, 0.0),
                    Eigen::VectorXd::Zero(4)};
  p0.Q(0, 0) = p0.Q(2, 2) = 1.0;
  p0.Q(0, 2) = p0.Q(2, 0) = -1.0;  // (x0 - x1)^2
  p0.Qf = 5.0 * p0.Q;
  test::LqPlayer p1{A,
                    B,
                    d({0, 0, 2.0, 0.1}),
                    d({1.0}),
                    d({0, 0, 10.0, 1.0}),
                    Eigen::Vector2d(1.0, 0.5),
                    Eigen::VectorXd::Zero(4)};
  p1.x_ref(2) = 3.0;
  return {p0, p1};
}

TEST(FalconLq, TwoPlayerPursuit) {
  expect_nash(pursuit(), 20, 0.25);
}

// Player i pulls towards the next player's position and its own start.
std::vector<test::LqPlayer> consensus() {
  Eigen::MatrixXd A(2, 2), B(2, 1);
  A << -0.2, 1.0, -0.5, -0.3;
  B << 0.1, 1.0;
  std::vector<test::LqPlayer> players;
  const double starts[3] = {-2.0, 0.5, 3.0};
  for (int i = 0; i < 3; ++i) {
    test::LqPlayer p{A,
                     B,
                     Eigen::MatrixXd::Zero(6, 6),
                     d({0.3 + 0.2 * i}),
                     Eigen::MatrixXd::Zero(6, 6),
                     Eigen::Vector2d(starts[i], 0.0),
                     Eigen::VectorXd::Zero(6)};
    const int j = (i + 1) % 3;
    p.Q(2 * i, 2 * i) += 1.0 + 0.5;
    p.Q(2 * j, 2 * j) += 1.0;
    p.Q(2 * i, 2 * j) -= 1.0;
    p.Q(2 * j, 2 * i) -= 1.0;
    p.Q(2 * i + 1, 2 * i + 1) += 0.2;
    p.x_ref(2 * i) = 0.0;
    p.Qf = 2.0 * p.Q;
    players.push_back(p);
  }
  return players;
}

TEST(FalconLq, ThreePlayerConsensus) {
  expect_nash(consensus(), 15, 0.4);
}

TEST(FalconLq, OpposingTermsWithStrictlyConvexOwnBlocks) {
  // Zero-sum-like: player 1 is rewarded for distance from player 0
  // (-0.5 w (x0 - x1)^2) but its own block stays convex (its own tracking
  // weight exceeds w).
  Eigen::MatrixXd A(2, 2), B(2, 1);
  A << 0, 1, 0, 0;
  B << 0, 1;
  test::LqPlayer p0{A,
                    B,
                    Eigen::MatrixXd::Zero(4, 4),
                    d({0.5}),
                    Eigen::MatrixXd::Zero(4, 4),
                    Eigen::Vector2d(0.0, 0.0),
                    Eigen::VectorXd::Zero(4)};
  p0.Q(0, 0) = p0.Q(2, 2) = 1.0;
  p0.Q(0, 2) = p0.Q(2, 0) = -1.0;
  p0.Qf = p0.Q;
  const double w = 0.6;
  test::LqPlayer p1{A,
                    B,
                    Eigen::MatrixXd::Zero(4, 4),
                    d({0.8}),
                    Eigen::MatrixXd::Zero(4, 4),
                    Eigen::Vector2d(1.0, 0.0),
                    Eigen::VectorXd::Zero(4)};
  p1.Q(0, 0) = -w;
  p1.Q(2, 2) = -w + 1.5;  // own block 0.9 > 0
  p1.Q(0, 2) = p1.Q(2, 0) = w;
  p1.Q(3, 3) = 0.3;
  p1.Qf = p1.Q;
  p1.Qf(2, 2) += 1.0;
  expect_nash({p0, p1}, 20, 0.25);
}

// A pursuit where the pursuer (player 0) must end at least 0.5 behind the
// evader: a' x_K <= b reads both players' states. As player 0's private
// constraint its multiplier enters player 0's stationarity only (a
// generalized Nash equilibrium); as a shared one it enters both (the
// variational equilibrium). FALCON must find each, matched to the stacked
// KKT system solved independently; the two differ, so the test tells them
// apart, and the Nash certificate finds no unilateral improvement.
struct StayBehindGame {
  std::vector<test::LqPlayer> players = pursuit();
  int K = 20;
  double dt = 0.25;
  Eigen::Vector4d a{1.0, 0.0, -1.0, 0.0};  // x_pursuer - x_evader <= -0.5
  double b = -0.5;

  StayBehindGame() {
    // The evader is pulled back by the pursuer's distance too, so that a
    // multiplier in its rows moves the equilibrium.
    test::LqPlayer& p1 = players[1];
    p1.Q(0, 0) += 0.5;
    p1.Q(2, 2) += 0.5;
    p1.Q(0, 2) = p1.Q(2, 0) = -0.5;
  }
  Game game(bool is_private) const {
    Game g = test::make_lq_game(players, K, dt);
    Constraint c;
    c.name = "stay_behind";
    c.function = std::make_shared<test::LinearStateConstraint>(a, b);
    c.timing = Constraint::Timing::kTerminal;
    if (is_private) c.owner = 0;
    g.constraints.push_back(c);
    g.finalize();
    return g;
  }
};

class FalconLqTerminalConstraint : public ::testing::TestWithParam<bool> {};

TEST_P(FalconLqTerminalConstraint, MatchesTheStackedKktEquilibrium) {
  const bool is_private = GetParam();
  const StayBehindGame setup;
  const auto& [players, K, dt, a, b] = std::tie(setup.players, setup.K, setup.dt, setup.a, setup.b);
  const Game game = setup.game(is_private);

  const test::LqConstrainedEquilibrium ref =
      test::lq_terminal_constrained_equilibrium(players, K, dt, a, b, is_private ? 0 : -1);
  const test::LqConstrainedEquilibrium other =
      test::lq_terminal_constrained_equilibrium(players, K, dt, a, b, is_private ? -1 : 0);
  ASSERT_GT(ref.multiplier, 0.1) << "the constraint must bind";
  ASSERT_GT((ref.U - other.U).norm(), 1e-2 * ref.U.norm())
      << "private and shared equilibria must differ for the test to tell them apart";

  // FALCON's weight schedule: SCvx*'s (grow on every multiplier update)
  // drives w to w_max = 1e8, where the subproblem's accuracy leaves the
  // constraint at 1.2e-8 and eps_feas = 1e-9 is out of reach.
  FalconSettings settings = tight_settings();
  settings.scvx.feasibility_progress = 0.75;
  FalconSolver solver(game, settings);
  const FalconResult r = solver.solve(zero_control_rollout(game));
  ASSERT_EQ(r.status, FalconStatus::kConverged) << r.message << " after " << r.iterations;
  const Eigen::MatrixXd U = joint_controls(r.trajectory);
  EXPECT_LT((U - ref.U).norm(), 1e-6 * ref.U.norm()) << "FALCON\n" << U << "\nKKT\n" << ref.U;
  ASSERT_EQ(r.inequality_multipliers.size(), 1);
  EXPECT_NEAR(r.inequality_multipliers(0), ref.multiplier, 1e-5 * ref.multiplier);

  expect_no_unilateral_improvement(game, r.trajectory);
}

INSTANTIATE_TEST_SUITE_P(PrivateAndShared, FalconLqTerminalConstraint, ::testing::Bool(),
                         [](const auto& info) { return info.param ? "Private" : "Shared"; });

// Best-response iteration (Gauss-Seidel, each best response Ipopt's solve of
// the player's own problem) is a second method: from the zero-control
// rollout it must certify the equilibrium the stacked KKT system gives.
BestResponseIteration best_responses_from_rest(const Game& game, int max_rounds, double tolerance,
                                               int ipopt_max_iter = 500) {
  GameEvaluator ev(game);
  IpoptOptions cert;
  cert.tol = 1e-12;
  cert.max_iter = ipopt_max_iter;
  BestResponseSettings s;
  s.max_rounds = max_rounds;
  s.tolerance = tolerance;
  const GameTrajectory start = zero_control_rollout(game);
  return iterate_best_responses(ev, start, nash_certificate(ev, start, cert), cert, s);
}

// The trajectory of the stacked KKT system's equilibrium (its states by the
// condensed dynamics).
GameTrajectory lq_trajectory(const std::vector<test::LqPlayer>& players, int K, double dt) {
  const test::LqCondensed c = test::lq_condensed(players, K, dt);
  const Eigen::MatrixXd U = test::lq_nash_controls(players, K, dt);
  const Eigen::VectorXd u = Eigen::Map<const Eigen::VectorXd>(U.data(), U.size());
  GameTrajectory z;
  int x_offset = 0;
  for (std::size_t i = 0; i < players.size(); ++i) {
    const auto n = players[i].A.rows(), m = players[i].B.cols();
    z.U.push_back(U.middleRows(c.uo[i], m));
    z.X.emplace_back(n, K + 1);
    for (int k = 0; k <= K; ++k)
      z.X.back().col(k) = (c.E[k] * c.x0 + c.F[k] * u).segment(x_offset, n);
    x_offset += static_cast<int>(n);
  }
  return z;
}

void expect_movers_alternate(const BestResponseIteration& it) {
  for (std::size_t j = 1; j < it.rounds.size(); ++j)
    EXPECT_NE(it.rounds[j].player, it.rounds[j - 1].player)
        << "a player at its best response moved again at move " << j;
}

TEST(BestResponses, CertifyTheConsensusGamesEquilibrium) {
  const std::vector<test::LqPlayer> players = consensus();
  const Game game = test::make_lq_game(players, 15, 0.4);
  const BestResponseIteration it = best_responses_from_rest(game, 200, 1e-12);
  ASSERT_EQ(it.outcome, BestResponseOutcome::kCertified) << it.rounds.size() << " moves";
  EXPECT_GT(it.rounds.size(), 3u) << "a coupled game takes more than one move per player";
  expect_movers_alternate(it);
  const Eigen::MatrixXd U_ref = test::lq_nash_controls(players, 15, 0.4);
  const Eigen::MatrixXd U = joint_controls(it.point);
  EXPECT_LT((U - U_ref).norm(), 1e-5 * U_ref.norm()) << "best responses\n"
                                                     << U << "\nKKT\n"
                                                     << U_ref;
}

// Best responses Ipopt cannot solve (one iteration allowed) are never taken:
// the iteration stops where it started, stuck, its gaps unsolved.
TEST(BestResponses, UnsolvedBestResponsesAreNotTaken) {
  const BestResponseIteration it =
      best_responses_from_rest(test::make_lq_game(consensus(), 15, 0.4), 200, 1e-12, 1);
  EXPECT_EQ(it.outcome, BestResponseOutcome::kStuck);
  EXPECT_TRUE(it.rounds.empty());
  ASSERT_EQ(it.gaps.size(), 3u);
  for (const NashGap& g : it.gaps) EXPECT_EQ(g.status, NlpStatus::kMaxIterations) << g.player;
}

// With a binding private constraint that reads the other player, the
// pursuer's best responses keep it; their fixed point is the generalized
// Nash equilibrium (not the variational one of the shared constraint).
TEST(BestResponses, CertifyTheGeneralizedEquilibriumOfAPrivateCoupledConstraint) {
  const StayBehindGame setup;
  const test::LqConstrainedEquilibrium ref = test::lq_terminal_constrained_equilibrium(
      setup.players, setup.K, setup.dt, setup.a, setup.b, /*owner=*/0);
  ASSERT_GT(ref.multiplier, 0.1) << "the constraint must bind";
  const BestResponseIteration it = best_responses_from_rest(setup.game(true), 200, 1e-12);
  ASSERT_EQ(it.outcome, BestResponseOutcome::kCertified) << it.rounds.size() << " moves";
  expect_movers_alternate(it);
  const Eigen::MatrixXd U = joint_controls(it.point);
  EXPECT_LT((U - ref.U).norm(), 1e-5 * ref.U.norm()) << "best responses\n"
                                                     << U << "\nKKT\n"
                                                     << ref.U;
}

// Each player tracks twice the other's position with opposite signs
// ((x0 - 2 x1)^2 and (x1 + 2 x0)^2): a unique equilibrium exists (the
// stacked KKT system is regular and its point certifies), but each round of
// best responses amplifies the deviation from it, so the iteration must end
// at its round limit with large gaps, never claim an equilibrium.
TEST(BestResponses, DivergingBestResponsesEndAtTheRoundLimit) {
  const Eigen::MatrixXd A = Eigen::MatrixXd::Zero(1, 1), B = Eigen::MatrixXd::Ones(1, 1);
  test::LqPlayer p0{A,
                    B,
                    Eigen::MatrixXd::Zero(2, 2),
                    d({0.05}),
                    Eigen::MatrixXd::Zero(2, 2),
                    Eigen::VectorXd::Constant(1, 1.0),
                    Eigen::VectorXd::Zero(2)};
  test::LqPlayer p1 = p0;
  p1.x0(0) = -0.5;
  p0.Q << 1.0, -2.0, -2.0, 4.0;
  p1.Q << 4.0, 2.0, 2.0, 1.0;
  p0.Qf = p0.Q;
  p1.Qf = p1.Q;
  const std::vector<test::LqPlayer> players = {p0, p1};
  const int K = 10;
  const double dt = 0.2;
  const Game game = test::make_lq_game(players, K, dt);
  expect_no_unilateral_improvement(game, lq_trajectory(players, K, dt));

  const BestResponseIteration it = best_responses_from_rest(game, 8, 1e-6);
  EXPECT_EQ(it.outcome, BestResponseOutcome::kRoundLimit);
  ASSERT_EQ(it.rounds.size(), 8u);
  expect_movers_alternate(it);
  for (const BestResponseRound& r : it.rounds) EXPECT_GT(r.relative_gap, 0.1);
  EXPECT_GT(std::abs(it.rounds.back().costs[0]), 10.0 * std::abs(it.rounds.front().costs[0]))
      << "the deviation must grow";
}

}  // namespace
}  // namespace wolf
