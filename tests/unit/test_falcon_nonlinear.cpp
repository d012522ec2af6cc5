// FALCON beyond LQ: derivatives of the inequality rows, a crossing game with
// a shared continuous-time keep-out constraint, a single nonlinear spacecraft
// against Ipopt on the same optimal control problem, and the SCvx* logic.
#include <gtest/gtest.h>

#include <limits>
#include <numbers>

#include "../support/finite_difference.hpp"
#include "../support/lq_games.hpp"
#include "wolf/dynamics/attitude_model.hpp"
#include "wolf/dynamics/augmented_model.hpp"
#include "wolf/dynamics/linear_model.hpp"
#include "wolf/dynamics/relative_orbit_model.hpp"
#include "wolf/dynamics/spacecraft_model.hpp"
#include "wolf/falcon/convex_subproblem.hpp"
#include "wolf/falcon/falcon_solver.hpp"
#include "wolf/falcon/nash_certificate.hpp"
#include "wolf/game/autodiff_terms.hpp"
#include "wolf/game/quadratic_cost.hpp"
#include "wolf/game/space_geometry.hpp"
#include "wolf/games/keep_out/constraint.hpp"
#include "wolf/sim/truth_simulator.hpp"

namespace wolf {
namespace {

constexpr double kRadius = 1.0;
constexpr double kInf = std::numeric_limits<double>::infinity();

// Two planar double integrators swap sides; the straight lines would collide.
Game crossing_game(int K = 20, double dt = 0.5) {
  Game game;
  game.intervals = K;
  game.dt_s = dt;
  const auto model = std::make_shared<LinearModel>(make_double_integrator(2));
  Player a, b;
  a.name = "a";
  b.name = "b";
  a.model = b.model = model;
  a.x0 = Eigen::Vector4d(-3.0, 0.05, 0.0, 0.0);
  b.x0 = Eigen::Vector4d(3.0, -0.05, 0.0, 0.0);
  a.control_norm_bounds.push_back({0, 2, 2.0});
  b.control_norm_bounds.push_back({0, 2, 2.0});
  game.players = {a, b};
  const JointLayout layout(game.players);
  auto cost = [&](int i, const Eigen::Vector2d& goal) {
    Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(8, 8), Qf = Eigen::MatrixXd::Zero(8, 8);
    Q.block(4 * i, 4 * i, 2, 2) = 0.1 * Eigen::Matrix2d::Identity();
    Qf.block(4 * i, 4 * i, 4, 4) = 20.0 * Eigen::Matrix4d::Identity();
    Eigen::VectorXd ref = Eigen::VectorXd::Zero(8);
    ref.segment<2>(4 * i) = goal;
    return std::make_shared<QuadraticCost>(layout, i, Q, Eigen::Matrix2d::Identity(), Qf, ref);
  };
  game.players[0].costs.push_back(cost(0, Eigen::Vector2d(3.0, 0.0)));
  game.players[1].costs.push_back(cost(1, Eigen::Vector2d(-3.0, 0.0)));
  Constraint keep_out;
  keep_out.name = "keep_out";
  keep_out.function = std::make_shared<KeepOutConstraint>(layout, 0, 0, 1, 0, 2, kRadius);
  keep_out.continuous_time = true;
  game.constraints.push_back(keep_out);
  game.finalize();
  return game;
}

TEST(GameEvaluator, InequalityRowJacobiansMatchFiniteDifferences) {
  const Game game = crossing_game(4, 0.5);
  GameEvaluator ev(game);
  // A trajectory that violates the keep-out so the accumulator is active.
  GameTrajectory z = zero_control_rollout(game);
  z.X[0].col(1) << -0.3, 0.1, 1.0, 0.2;
  z.X[1].col(1) << 0.2, -0.1, -1.0, 0.1;
  z.U[0].col(1) << 0.7, -0.4;
  z.U[1].col(1) << -0.5, 0.3;
  const JointLayout& L = game.layout;
  int checked_accumulators = 0, met_accumulators = 0;
  for (const auto& b : ev.blocks()) {
    const int k = b.knot;
    Eigen::VectorXd c(b.dim);
    Eigen::MatrixXd J(b.dim, L.nw());
    ev.block_jacobian(b, z, c, J);
    Eigen::VectorXd w(L.nw());
    z.stage_vector(L, k, w);
    auto f = [&](const Eigen::VectorXd& wv) {
      GameTrajectory zz = z;
      for (int p = 0; p < 2; ++p) {
        zz.X[p].col(k) = wv.segment(L.x_offset(p), L.n(p));
        if (k < game.intervals) zz.U[p].col(k) = wv.segment(L.w_u_offset(p), L.m(p));
      }
      Eigen::VectorXd out(b.dim);
      ev.block_value(b, zz, out);
      return out;
    };
    const Eigen::MatrixXd J_fd = test::central_difference(f, w);
    EXPECT_LE(test::worst_excess(J, J_fd, 1e-8, 1e-6), 0.0) << "knot " << k << "\nJ\n"
                                                            << J << "\nFD\n"
                                                            << J_fd;
    if (b.kind != InequalityBlock::Kind::kAccumulator) continue;
    if (k == 1) {
      EXPECT_GT(c(0), 0.0);  // violated between knots
      EXPECT_GT(J.cwiseAbs().maxCoeff(), 1e-3);
      ++checked_accumulators;
    } else if (c(0) == -game.continuous_time_eps) {
      EXPECT_EQ(J.cwiseAbs().maxCoeff(), 0.0);  // met at every stage: no increment, no slope
      ++met_accumulators;
    }
  }
  EXPECT_EQ(checked_accumulators, 1);
  EXPECT_GE(met_accumulators, 1);
}

TEST(GameEvaluator, InfeasibilityIsTheNormOfDefectsAndPositiveRows) {
  const Game game = crossing_game(4, 0.5);
  GameEvaluator ev(game);
  GameTrajectory z = zero_control_rollout(game);
  z.X[0].col(2) << -0.2, 0.1, 0.5, 0.0;  // a defect and a keep-out violation
  z.X[1].col(2) << 0.1, 0.0, 0.0, 0.0;
  double sum = 0.0;
  for (int i = 0; i < 2; ++i)
    for (int k = 0; k < game.intervals; ++k) {
      Eigen::VectorXd g(4);
      ev.defect(i, z, k, g);
      sum += g.squaredNorm();
    }
  for (const auto& b : ev.blocks()) {
    Eigen::VectorXd c(b.dim);
    ev.block_value(b, z, c);
    sum += c.cwiseMax(0.0).squaredNorm();
  }
  EXPECT_GT(sum, 1.0);
  EXPECT_DOUBLE_EQ(ev.infeasibility(z), std::sqrt(sum));
}

// A rate reading both spacecraft's attitudes and the first one's rates:
// curved in them, and through the attitude kinematics in the knot's rates
// and torques.
struct AttitudeRate {
  static constexpr int kDim = 1;
  int x0, x1;  // the players' state offsets in w
  template <class T>
  void operator()(double, const Eigen::Matrix<T, Eigen::Dynamic, 1>& w,
                  Eigen::Matrix<T, Eigen::Dynamic, 1>& c) const {
    const Vec3<T> s0(w(x0), w(x0 + 1), w(x0 + 2)), s1(w(x1), w(x1 + 1), w(x1 + 2));
    const Vec3<T> w0(w(x0 + 3), w(x0 + 4), w(x0 + 5));
    c(0) = (s0 - s1).squaredNorm() + s0(2) * w0.squaredNorm() + T(0.5) * s0(0) * s0(1) * s1(2);
  }
  std::vector<int> inputs() const {
    return {x0, x0 + 1, x0 + 2, x0 + 3, x0 + 4, x0 + 5, x1, x1 + 1, x1 + 2};
  }
};

// The integral row's curvature in one interval's variables (x_k, u_k) is the
// quadrature's between the knots, the attitude flow's included: it matches
// second differences of the row's value (nothing but values), for the owner
// alone (the other player held) and for both players. The rate's Hessian at
// the knot alone (a rectangle rule) misses the entries the flow makes: in
// the torques it is zero, in the rates it lacks the attitude's share.
TEST(GameEvaluator, AnIntegralRowsCurvatureIsItsQuadraturesBetweenTheKnots) {
  Game game;
  game.intervals = 3;
  game.dt_s = 10.0;  // a slew of ~1 rad per interval
  game.continuous_time_substeps = 2;
  const auto model = std::make_shared<AttitudeModel>(Eigen::Vector3d(10.0, 12.0, 8.0).asDiagonal());
  Player a, b;
  a.name = "a";
  b.name = "b";
  a.model = b.model = model;
  a.x0 = (Eigen::VectorXd(6) << 0.1, -0.2, 0.3, 0.05, 0.08, -0.04).finished();
  b.x0 = (Eigen::VectorXd(6) << -0.3, 0.1, 0.2, -0.02, 0.06, 0.1).finished();
  game.players = {a, b};
  const JointLayout layout(game.players);
  for (std::size_t i = 0; i < 2; ++i)
    game.players[i].costs.push_back(std::make_shared<QuadraticCost>(
        layout, static_cast<int>(i), Eigen::MatrixXd::Zero(12, 12), Eigen::Matrix3d::Identity(),
        Eigen::MatrixXd::Zero(12, 12), Eigen::VectorXd::Zero(12)));
  Constraint rate;
  rate.name = "attitude_budget";
  rate.function = std::make_shared<AutoDiffConstraint<AttitudeRate>>(
      AttitudeRate{layout.x_offset(0), layout.x_offset(1)});
  rate.owner = 0;
  rate.timing = Constraint::Timing::kIntegral;
  rate.integral_bound = 1.0;
  game.constraints.push_back(rate);
  game.finalize();
  GameEvaluator ev(game);
  GameTrajectory z = zero_control_rollout(game);
  const int k = 1;
  z.U[0].col(k) << 0.04, -0.03, 0.05;
  z.U[1].col(k) << -0.02, 0.05, 0.01;
  const InequalityBlock& block = ev.blocks().front();
  ASSERT_EQ(block.kind, InequalityBlock::Kind::kIntegral);
  const Eigen::VectorXd nu = Eigen::VectorXd::Constant(1, 3.0);
  const JointLayout& L = game.layout;

  for (const std::vector<int>& players : {std::vector<int>{0}, std::vector<int>{0, 1}}) {
    int size = 0;
    for (int i : players) size += L.n(i) + L.m(i);
    Eigen::MatrixXd H(size, size);
    ev.weighted_block_hessian(block, z, k, nu, players, H);
    // nu times the row, as a function of the listed players' (x_k, u_k).
    auto with = [&](const Eigen::VectorXd& v) {
      GameTrajectory zz = z;
      for (int first = 0; int i : players) {
        zz.X[i].col(k) = v.segment(first, L.n(i));
        zz.U[i].col(k) = v.segment(first + L.n(i), L.m(i));
        first += L.n(i) + L.m(i);
      }
      return zz;
    };
    Eigen::VectorXd v0(size);
    for (int first = 0; int i : players) {
      v0.segment(first, L.n(i)) = z.X[i].col(k);
      v0.segment(first + L.n(i), L.m(i)) = z.U[i].col(k);
      first += L.n(i) + L.m(i);
    }
    auto value = [&](const Eigen::VectorXd& v) {
      Eigen::VectorXd c(1);
      ev.block_value(block, with(v), c);
      return nu(0) * c(0);
    };
    const double h = 1e-4;
    Eigen::MatrixXd H_fd(size, size);
    for (int r = 0; r < size; ++r)
      for (int c = 0; c < size; ++c) {
        auto at = [&](double sr, double sc) {
          Eigen::VectorXd v = v0;
          v(r) += sr * h;
          v(c) += sc * h;
          return value(v);
        };
        H_fd(r, c) = (at(1, 1) - at(1, -1) - at(-1, 1) + at(-1, -1)) / (4.0 * h * h);
      }
    const double scale = H_fd.cwiseAbs().maxCoeff();
    EXPECT_LE(test::worst_excess(H, H_fd, 1e-5 * scale, 1e-4), 0.0)
        << players.size() << " player(s)\nH\n"
        << H << "\nsecond differences\n"
        << H_fd;
    // The flow's entries: the first player's torques (rows 6..8).
    EXPECT_GT(H_fd.block(6, 6, 3, 3).cwiseAbs().maxCoeff(), 0.05 * scale);
  }
}

TEST(PlayerProblem, DerivativesMatchFiniteDifferences) {
  const Game game = crossing_game(4, 0.5);
  GameEvaluator ev(game);
  GameTrajectory z = zero_control_rollout(game);
  z.X[1].col(2) << -2.5, 0.2, 0.3, -0.1;  // close to player a: keep-out rows active
  z.U[0].col(1) << 0.4, -0.2;
  PlayerProblem problem(ev, 0, z);
  Eigen::VectorXd x(problem.variable_count());
  problem.initial_point(x);
  x += 0.1 * Eigen::VectorXd::LinSpaced(x.size(), -1.0, 1.0);
  Eigen::VectorXd grad(x.size());
  problem.gradient(x, grad);
  auto f = [&](const Eigen::VectorXd& v) {
    return Eigen::VectorXd::Constant(1, problem.objective(v));
  };
  EXPECT_LE(test::worst_excess(grad.transpose(), test::central_difference(f, x), 1e-7, 1e-6), 0.0);
  const SparsityPattern& p = problem.jacobian_pattern();
  std::vector<double> values(p.size());
  problem.jacobian_values(x, values.data());
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(problem.constraint_count(), x.size());
  for (int e = 0; e < p.size(); ++e) J(p.rows[e], p.cols[e]) += values[e];
  auto g = [&](const Eigen::VectorXd& v) {
    Eigen::VectorXd out(problem.constraint_count());
    problem.constraints(v, out);
    return out;
  };
  EXPECT_LE(test::worst_excess(J, test::central_difference(g, x), 1e-7, 1e-6), 0.0);
}

// Flies each plan with ZOH controls through CVODE and integrates the cubic
// penalty max(0, r - |p_a - p_b|)^3 densely (trapezoid, 1 ms) over every
// interval; returns the largest interval integral.
double worst_dense_penalty_integral(const Game& game, const GameTrajectory& z) {
  std::vector<std::unique_ptr<PiecewiseConstantControl>> laws;
  std::vector<TruthAgent> agents;
  for (int i = 0; i < 2; ++i) {
    std::vector<PiecewiseConstantControl::Segment> segments;
    for (int k = 0; k < game.intervals; ++k)
      segments.push_back({game.time(k), game.time(k + 1), z.U[i].col(k)});
    laws.push_back(std::make_unique<PiecewiseConstantControl>(2, segments));
    agents.push_back({game.players[i].model.get(), laws.back().get(), nullptr, game.players[i].x0});
  }
  IntegratorSettings s;
  s.rtol = 1e-11;
  s.atol = 1e-11;
  const double dt = 1e-3;
  const TruthResult r = simulate_truth(agents, 0.0, game.time(game.intervals), dt, s);
  EXPECT_EQ(r.status, SimStatus::kSuccess);
  std::vector<double> integral(game.intervals, 0.0);
  auto q = [&](Eigen::Index k) {
    const double c =
        kRadius - (r.agents[0].x.row(k).head<2>() - r.agents[1].x.row(k).head<2>()).norm();
    return c > 0.0 ? c * c * c : 0.0;
  };
  for (Eigen::Index k = 0; k + 1 < r.t_s.size(); ++k) {
    const int interval =
        std::min(static_cast<int>(r.t_s(k) / game.dt_s + 1e-9), game.intervals - 1);
    integral[interval] += 0.5 * (q(k) + q(k + 1)) * (r.t_s(k + 1) - r.t_s(k));
  }
  return *std::max_element(integral.begin(), integral.end());
}

TEST(FalconNonlinear, CrossingGameWithSharedContinuousTimeKeepOut) {
  const Game game = crossing_game();
  FalconSolver solver(game, FalconSettings{});  // SCvx* defaults
  const FalconResult r = solver.solve(zero_control_rollout(game));
  ASSERT_EQ(r.status, FalconStatus::kConverged) << r.message;
  EXPECT_LT(r.final_infeasibility, FalconSettings{}.scvx.eps_feas);

  // Continuous time: on the true continuous trajectories, every interval's
  // integral of max(0, c)^3 stays within eps (10 % for the quadrature of the
  // RK4 sub-steps); planning the same game at the knots only does not.
  const double eps = game.continuous_time_eps;
  EXPECT_LT(worst_dense_penalty_integral(game, r.trajectory), 1.1 * eps);
  Game knots_only = crossing_game();
  knots_only.constraints[0].continuous_time = false;
  FalconSolver knot_solver(knots_only, FalconSettings{});
  const FalconResult r_knots = knot_solver.solve(zero_control_rollout(knots_only));
  ASSERT_EQ(r_knots.status, FalconStatus::kConverged);
  EXPECT_GT(worst_dense_penalty_integral(knots_only, r_knots.trajectory), 3.0 * eps);

  // One shared multiplier vector: positive on the active knot rows.
  GameEvaluator ev(game);
  double largest_active = 0.0;
  for (const auto& b : ev.blocks()) {
    if (b.kind != InequalityBlock::Kind::kNode) continue;
    Eigen::VectorXd c(1);
    ev.block_value(b, r.trajectory, c);
    const double mu = r.inequality_multipliers(b.first_row);
    EXPECT_GE(mu, -1e-8);
    if (c(0) > -1e-6) largest_active = std::max(largest_active, mu);
    if (c(0) < -0.1) {
      EXPECT_LT(mu, 1e-6) << "inactive row at knot " << b.knot;
    }
  }
  EXPECT_GT(largest_active, 1e-3);

  IpoptOptions cert;
  cert.tol = 1e-9;
  for (const NashGap& g : nash_certificate(ev, r.trajectory, cert)) {
    EXPECT_TRUE(succeeded(g.status)) << g.player << " " << to_string(g.status);
    EXPECT_LT(g.relative_gap, 1e-5) << g.player;
    EXPECT_LT(g.best_response_infeasibility, 1e-6) << g.player;
  }
}

// keep_out_accumulator_eps is the integral of the shallowest half-dip of
// depth delta that the relative acceleration allows, c = delta - a tau^2 / 2:
// a deeper dip integrates to more (the bound is tight, not loose).
TEST(KeepOut, AccumulatorEpsIsTheIntegralOfTheSlowestHalfDip) {
  for (const double a : {0.02, 4.0})
    for (const double depth : {0.01, 0.05}) {
      const double half_width = std::sqrt(2.0 * depth / a);
      const int n = 200000;
      double integral = 0.0;
      for (int j = 0; j < n; ++j) {
        const double tau = (j + 0.5) * half_width / n;
        integral += std::pow(depth - 0.5 * a * tau * tau, 3) * half_width / n;
      }
      EXPECT_NEAR(keep_out_accumulator_eps(depth, a), integral, 1e-6 * integral);
      EXPECT_GT(keep_out_accumulator_eps(1.1 * depth, a), integral);
    }
}

TEST(FalconNonlinear, SinglePlayerEqualsIpoptOnTheSameProblem) {
  // Rendezvous on an elliptic chief: nonlinear, time-varying relative motion
  // with a thrust bound that is active early on.
  KeplerElements el;
  el.semi_major_axis_m = 6878137.0;
  el.eccentricity = 0.05;
  const ChiefOrbit chief(el);
  Game game;
  game.intervals = 12;
  game.dt_s = 25.0;
  Player p;
  p.name = "sc";
  p.model = std::make_shared<RelativeOrbitModel>(chief, 100.0);
  p.x0 = (Eigen::VectorXd(6) << 20.0, -80.0, 10.0, 0.0, 0.03, 0.0).finished();
  p.control_norm_bounds = {{0, 3, 0.1}};
  p.state_scale = (Eigen::VectorXd(6) << 10, 10, 10, 0.1, 0.1, 0.1).finished();
  game.players = {p};
  const JointLayout layout(game.players);
  Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(6, 6), Qf = 10.0 * Eigen::MatrixXd::Identity(6, 6);
  Q.topLeftCorner(3, 3) = 1e-3 * Eigen::Matrix3d::Identity();
  Qf.bottomRightCorner(3, 3) *= 100.0;
  game.players[0].costs.push_back(std::make_shared<QuadraticCost>(
      layout, 0, Q, 10.0 * Eigen::Matrix3d::Identity(), Qf, Eigen::VectorXd::Zero(6)));
  game.finalize();

  // The cost is accurate to about |lambda| chi: the terminal weights price a
  // metre of dynamics defect at ~2e5, so matching Ipopt's optimum to 1e-6
  // of the cost (6400) needs defects below ~1e-8, not the default eps_feas.
  FalconSettings settings;
  settings.scvx.eps_feas = 1e-9;
  FalconSolver solver(game, settings);
  const FalconResult r = solver.solve(zero_control_rollout(game));
  ASSERT_EQ(r.status, FalconStatus::kConverged) << r.message;

  // Ipopt directly on the nonlinear problem, from the zero-control rollout.
  GameEvaluator ev(game);
  PlayerProblem direct(ev, 0, zero_control_rollout(game));
  IpoptOptions options;  // quasi-Newton: no exact Hessian of the RK4 map
  options.tol = 1e-7;
  options.max_iter = 5000;
  IpoptSolver ipopt(options);
  const NlpResult d = ipopt.solve(direct);
  ASSERT_TRUE(succeeded(d.status))
      << to_string(d.status) << " after " << d.iterations << ": " << d.message;
  const GameTrajectory zd = direct.trajectory(d.x);
  const double J_falcon = ev.player_cost(0, r.trajectory), J_direct = ev.player_cost(0, zd);
  EXPECT_NEAR(J_falcon, J_direct, 1e-6 * std::abs(J_direct));
  EXPECT_LT((r.trajectory.U[0] - zd.U[0]).norm(), 1e-3 * zd.U[0].norm());
  EXPECT_LT((r.trajectory.X[0] - zd.X[0]).norm(), 1e-4 * zd.X[0].norm());
  // The thrust bound is active somewhere (the problem is not trivially unconstrained).
  EXPECT_GT(r.trajectory.U[0].colwise().norm().maxCoeff(), 0.1 - 1e-6);
}

// Player a's delivered delta-v, the smoothed |u_a| (eps 1e-3 m/s^2: sharply
// curved at zero, like the thruster term of the jammer's detection rate).
struct DeltaVRate {
  static constexpr int kDim = 1;
  int u_offset;
  template <class T>
  void operator()(double, const Eigen::Matrix<T, Eigen::Dynamic, 1>& w,
                  Eigen::Matrix<T, Eigen::Dynamic, 1>& c) const {
    const Vec3<T> u(w(u_offset), w(u_offset + 1), T(0.0));
    c(0) = smooth_norm(u, 1e-3);
  }
  std::vector<int> inputs() const { return {u_offset, u_offset + 1}; }
};

// The crossing game with a delta-v budget on player a that binds (a would
// spend ~4.6 m/s unconstrained): a convex row. Linearised with no curvature,
// the model over-predicts every step's reduction near the thrust's zero and
// the trust region collapses far from the equilibrium (the players' costs
// stay ~25 times too high); with the penalised row's curvature in the
// own-block Hessian the same solve becomes feasible with the budget active
// and within 1 % of an equilibrium by each player's best response (after 150
// iterations its merit still creeps, ~6e-5 per iteration: the model is
// pessimistic where the row is slack, so it does not reach eps_opt).
// The crossing game with player a's private delta-v budget (m/s).
Game crossing_game_with_budget(double delta_v_m_s) {
  Game game = crossing_game();
  Constraint budget;
  budget.name = "delta_v_budget";
  budget.function =
      std::make_shared<AutoDiffConstraint<DeltaVRate>>(DeltaVRate{game.layout.w_u_offset(0)});
  budget.owner = 0;
  budget.timing = Constraint::Timing::kIntegral;
  budget.integral_bound = delta_v_m_s;
  game.constraints.push_back(budget);
  game.finalize();
  return game;
}

// FALCON from the zero-control rollout with one curvature option set.
FalconResult solve_with(const Game& game, bool FalconSettings::*option, bool on,
                        int max_iterations) {
  FalconSettings settings;
  settings.*option = on;
  settings.scvx.max_iterations = max_iterations;
  return FalconSolver(game, settings).solve(zero_control_rollout(game));
}

// FALCON from the zero-control rollout with one multiplier update.
FalconResult solve_with_update(const Game& game, MultiplierUpdate update, int max_iterations) {
  FalconSettings settings;
  settings.scvx.max_iterations = max_iterations;
  settings.scvx.multiplier_update = update;
  return FalconSolver(game, settings).solve(zero_control_rollout(game));
}
constexpr MultiplierUpdate kBothUpdates[] = {MultiplierUpdate::kResidual,
                                             MultiplierUpdate::kSubproblem};

// Both players' costs of a two-player plan.
double cost_sum(GameEvaluator& ev, const GameTrajectory& z) {
  return ev.player_cost(0, z) + ev.player_cost(1, z);
}

TEST(FalconNonlinear, RowCurvatureReachesTheEquilibriumWhereTheLinearisedBudgetStalls) {
  const Game game = crossing_game_with_budget(2.5);
  GameEvaluator ev(game);
  const auto solve = [&](bool on) {
    return solve_with(game, &FalconSettings::row_curvature, on, 150);
  };
  const FalconResult with = solve(true), without = solve(false);
  EXPECT_LT(with.final_infeasibility, 1e-6);
  std::vector<Eigen::MatrixXd> defects;
  Eigen::VectorXd h;
  ev.residuals(with.trajectory, defects, h);
  for (const auto& b : ev.blocks()) {
    if (game.constraints[b.constraint].name == "delta_v_budget") {
      EXPECT_NEAR(h(b.first_row), 0.0, 1e-5);  // the budget is active
    }
  }
  IpoptOptions cert;
  cert.tol = 1e-9;
  for (const NashGap& g : nash_certificate(ev, with.trajectory, cert))
    EXPECT_LT(g.relative_gap, 1e-2) << g.player;
  EXPECT_GT(cost_sum(ev, without.trajectory), 10.0 * cost_sum(ev, with.trajectory));
}

// The same budget declaring its rate as the convex term it is
// (Constraint::convex_terms): the subproblems keep sum_k dt |u_k|_eps exact.
Game crossing_game_with_exact_budget(double delta_v_m_s) {
  Game game = crossing_game_with_budget(delta_v_m_s);
  game.constraints.back().convex_terms = {{0, game.layout.w_u_offset(0), 2, 1.0, 1e-3, 1.0}};
  game.finalize();
  return game;
}

// r converged to an equilibrium certified to 1e-6 with the game's last
// inequality block (its budget) active.
void expect_certified_with_active_budget(GameEvaluator& ev, const FalconResult& r) {
  EXPECT_EQ(r.status, FalconStatus::kConverged) << r.message;
  EXPECT_LT(r.final_infeasibility, 1e-6);
  std::vector<Eigen::MatrixXd> defects;
  Eigen::VectorXd h;
  ev.residuals(r.trajectory, defects, h);
  EXPECT_NEAR(h(ev.blocks().back().first_row), 0.0, 1e-5);
  IpoptOptions cert;
  cert.tol = 1e-10;
  for (const NashGap& g : nash_certificate(ev, r.trajectory, cert))
    EXPECT_LT(g.relative_gap, 1e-6) << g.player;
}

// The linearised smoothed norm misses a change of the row of the first order
// in the step (its gradient vanishes at zero thrust, and a step through zero
// flips it), so the linearised budget above creeps within 1 % of an
// equilibrium in 150 iterations; kept exact, the same game converges to an
// equilibrium certified to 1e-6 with the budget active.
TEST(FalconNonlinear, AnExactConvexTermReachesTheCertifiedEquilibriumWhereTheLinearisedOneCreeps) {
  const Game game = crossing_game_with_exact_budget(2.5);
  GameEvaluator ev(game);
  expect_certified_with_active_budget(ev,
                                      solve_with(game, &FalconSettings::row_curvature, true, 150));
}

// The subproblem's own multipliers as the augmented Lagrangian's
// (MultiplierUpdate::kSubproblem) reach the same equilibrium as SCvx*'s
// residual update, certified to 1e-6 with the budget active: at a fixed
// point the two updates coincide.
TEST(FalconNonlinear, TheSubproblemsMultipliersReachTheSameCertifiedEquilibrium) {
  const Game game = crossing_game_with_exact_budget(2.5);
  GameEvaluator ev(game);
  const FalconResult residual = solve_with_update(game, MultiplierUpdate::kResidual, 150);
  const FalconResult subproblem = solve_with_update(game, MultiplierUpdate::kSubproblem, 150);
  ASSERT_EQ(residual.status, FalconStatus::kConverged) << residual.message;
  expect_certified_with_active_budget(ev, subproblem);
  EXPECT_GT(subproblem.inequality_multipliers(ev.blocks().back().first_row), 0.0);
  for (int i = 0; i < 2; ++i) {
    const double scale = residual.trajectory.U[i].cwiseAbs().maxCoeff();
    EXPECT_LT((subproblem.trajectory.U[i] - residual.trajectory.U[i]).cwiseAbs().maxCoeff(),
              1e-4 * scale)
        << "player " << i;
  }
}

TEST(FalconNonlinear, AConvexTermOutsideOnePlayersControlsOrWithoutSmoothingIsRefused) {
  Game game = crossing_game_with_exact_budget(2.5);
  game.constraints.back().convex_terms[0].offset = 0;  // player a's position
  EXPECT_THROW(game.finalize(), std::invalid_argument);
  game = crossing_game_with_exact_budget(2.5);
  game.constraints.back().convex_terms[0].eps = 0.0;
  EXPECT_THROW(game.finalize(), std::invalid_argument);
  game = crossing_game_with_exact_budget(2.5);
  game.constraints.back().timing = Constraint::Timing::kPath;
  EXPECT_THROW(game.finalize(), std::invalid_argument);
}

// A row that is its convex term alone (the delta-v budget, which reads no
// state): the subproblem's row at any point, far from the reference and
// through zero thrust, is the row itself; its Jacobian and its part of the
// Lagrangian Hessian are the row's derivatives (central differences of the
// subproblem's own row).
TEST(FalconNonlinear, TheSubproblemKeepsADeclaredConvexTermExact) {
  const Game game = crossing_game_with_exact_budget(2.5);
  GameEvaluator ev(game);
  ConvexSubproblem sub(ev);
  PenaltyState penalty;
  for (int i = 0; i < game.layout.players(); ++i)
    penalty.lambda.push_back(Eigen::MatrixXd::Zero(game.layout.n(i), game.intervals));
  penalty.mu = Eigen::VectorXd::Zero(ev.inequality_rows());
  sub.set_penalty(penalty);
  sub.set_trust_radius(1e3);
  GameTrajectory reference = zero_control_rollout(game);
  std::srand(3);
  reference.U[0] = 0.05 * Eigen::MatrixXd::Random(game.layout.m(0), game.intervals);
  ASSERT_TRUE(sub.linearize(reference));
  // Variables per player: [x_k, u_k, xi_k] for k < K, then x_K (player a first).
  const int n = game.layout.n(0), m = game.layout.m(0), stride = 2 * n + m;
  Eigen::VectorXd z(sub.variable_count());
  sub.initial_point(z);
  for (int k = 0; k < game.intervals; ++k)
    z.segment(k * stride + n, m) = -reference.U[0].col(k) + 0.3 * Eigen::VectorXd::Random(m);
  const int budget = ev.blocks().back().first_row;
  int row = budget;  // after the dynamics' rows
  for (int i = 0; i < game.layout.players(); ++i) row += game.intervals * game.layout.n(i);
  const int rows = sub.constraint_count(), vars = sub.variable_count();
  const int slack = vars - ev.inequality_rows() + budget;  // zeta, after all players
  Eigen::VectorXd xl(vars), xu(vars), gl(rows), gu(rows), g(rows);
  sub.bounds(xl, xu, gl, gu);
  const auto model_row = [&](const Eigen::VectorXd& at) {
    sub.constraints(at, g);
    return g(row) + at(slack) - gu(row);  // cbar + J (w - wbar) + R(u)
  };
  std::vector<Eigen::MatrixXd> defects;
  Eigen::VectorXd h;
  ev.residuals(sub.trajectory(z), defects, h);
  EXPECT_NEAR(model_row(z), h(budget), 1e-12 * game.constraints.back().integral_bound);

  // The budget row of the subproblem's Jacobian at `at`, dense.
  const SparsityPattern& jp = sub.jacobian_pattern();
  std::vector<double> jv(static_cast<std::size_t>(jp.size()));
  const auto row_jacobian = [&](const Eigen::VectorXd& at) {
    sub.jacobian_values(at, jv.data());
    Eigen::VectorXd J = Eigen::VectorXd::Zero(vars);
    for (int e = 0; e < jp.size(); ++e)
      if (jp.rows[e] == row) J(jp.cols[e]) += jv[e];
    return J;
  };
  Eigen::VectorXd J = row_jacobian(z);
  J(slack) += 1.0;  // model_row adds the slack back
  const Eigen::MatrixXd J_fd = test::central_difference(
      [&](const Eigen::VectorXd& at) { return Eigen::VectorXd::Constant(1, model_row(at)); }, z);
  EXPECT_LT((J.transpose() - J_fd).cwiseAbs().maxCoeff(), 1e-6);

  // The row's part of the Lagrangian Hessian: multiplier 1 on it, 0 elsewhere.
  Eigen::VectorXd lambda = Eigen::VectorXd::Zero(rows);
  lambda(row) = 1.0;
  const SparsityPattern& hp = sub.hessian_pattern();
  std::vector<double> hv(static_cast<std::size_t>(hp.size()));
  sub.hessian_values(z, 0.0, lambda, hv.data());
  for (int k = 0; k < game.intervals; ++k) {
    const int u = k * stride + n;
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(m, m);
    for (int e = 0; e < hp.size(); ++e) {
      const int r = hp.rows[e] - u, c = hp.cols[e] - u;
      if (r >= 0 && r < m && c >= 0 && c < m) H(r, c) += hv[e];
    }
    // Differences of the row's Jacobian in this knot's controls.
    const Eigen::MatrixXd H_fd = test::central_difference(
        [&](const Eigen::VectorXd& uk) {
          Eigen::VectorXd at = z;
          at.segment(u, m) = uk;
          return Eigen::VectorXd(row_jacobian(at).segment(u, m));
        },
        z.segment(u, m), 1e-5);
    const Eigen::MatrixXd H_sym = H.selfadjointView<Eigen::Lower>();
    EXPECT_LT((H_sym - H_fd).cwiseAbs().maxCoeff(), 1e-5 * (1.0 + H_fd.cwiseAbs().maxCoeff())) << k;
  }
}

// Delivered delta-v of a planar double integrator as a state,
// e' = sqrt(|u|^2 + eps^2) - eps (eps 1e-3 m/s^2): the smoothed norm's sharp
// curvature at zero thrust now sits in the dynamics, as the tube layer's
// D(|u|) sits in Phi' = -alpha Phi + D(|u|) + eta.
class DeltaVState final : public AugmentedState {
 public:
  const VectorLayout& layout() const override { return layout_; }
  void rate(double, const VecRef&, const VecRef& u, VecOut rate) const override {
    rate(0) = std::sqrt(u.head<2>().squaredNorm() + kEps * kEps) - kEps;
  }
  void rate_jacobians(double, const VecRef&, const VecRef& u, MatOut dx, MatOut du) const override {
    dx.setZero();
    du.setZero();
    du.leftCols<2>() = u.head<2>().transpose() / std::sqrt(u.head<2>().squaredNorm() + kEps * kEps);
  }

 private:
  static constexpr double kEps = 1e-3;
  VectorLayout layout_{{{"delta_v_m_s", 1, "m/s"}}};
};

// The crossing game with player a's delta-v as its fifth state, capped by a
// box (a hard bound of the subproblems) at `delta_v_m_s`: the budget binds
// through the dynamics, whose defect's multiplier carries it.
Game crossing_game_with_delta_v_state(double delta_v_m_s) {
  const Game base = crossing_game();
  Game game;
  game.intervals = base.intervals;
  game.dt_s = base.dt_s;
  std::vector<std::unique_ptr<AugmentedState>> augmented;
  augmented.push_back(std::make_unique<DeltaVState>());
  Player a = base.players[0], b = base.players[1];
  a.state_scale.resize(0);  // finalize() sizes it for five states
  a.model = std::make_shared<AugmentedModel>(
      std::make_unique<LinearModel>(make_double_integrator(2)), std::move(augmented));
  a.x0 = Eigen::Vector<double, 5>(-3.0, 0.05, 0.0, 0.0, 0.0);
  a.x_lower = Eigen::VectorXd::Constant(5, -kInf);
  a.x_upper = Eigen::VectorXd::Constant(5, kInf);
  a.x_upper(4) = delta_v_m_s;
  a.costs.clear();
  b.costs.clear();
  game.players = {a, b};
  const JointLayout layout(game.players);
  for (int i = 0; i < 2; ++i) {
    const int off = layout.x_offset(i);
    Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(9, 9), Qf = Eigen::MatrixXd::Zero(9, 9);
    Q.block(off, off, 2, 2) = 0.1 * Eigen::Matrix2d::Identity();
    Qf.block(off, off, 4, 4) = 20.0 * Eigen::Matrix4d::Identity();
    Eigen::VectorXd ref = Eigen::VectorXd::Zero(9);
    ref.segment<2>(off) = Eigen::Vector2d(i == 0 ? 3.0 : -3.0, 0.0);
    game.players[i].costs.push_back(
        std::make_shared<QuadraticCost>(layout, i, Q, Eigen::Matrix2d::Identity(), Qf, ref));
  }
  Constraint keep_out = base.constraints[0];
  keep_out.function = std::make_shared<KeepOutConstraint>(layout, 0, 0, 1, 0, 2, kRadius);
  game.constraints.push_back(keep_out);
  game.finalize();
  return game;
}

// Without the dynamics' curvature the model over-predicts every step's
// reduction near zero thrust (as the linearised budget row did) and the
// players' costs stay ~20 times too high after 300 iterations; with it
// FALCON converges to a certified equilibrium with the budget active.
TEST(FalconNonlinear, DynamicsCurvatureReachesTheEquilibriumWhereTheLinearisedDynamicsStall) {
  const Game game = crossing_game_with_delta_v_state(2.5);
  GameEvaluator ev(game);
  const auto solve = [&](bool on) {
    return solve_with(game, &FalconSettings::dynamics_curvature, on, 300);
  };
  const FalconResult with = solve(true), without = solve(false);
  ASSERT_EQ(with.status, FalconStatus::kConverged) << with.message;
  EXPECT_NEAR(with.trajectory.X[0](4, game.intervals), 2.5, 1e-5);  // the budget binds
  IpoptOptions cert;
  cert.tol = 1e-10;
  for (const NashGap& g : nash_certificate(ev, with.trajectory, cert)) {
    EXPECT_EQ(g.status, NlpStatus::kSolved) << g.player;
    EXPECT_LT(std::abs(g.relative_gap), 1e-6) << g.player;
  }
  EXPECT_NE(without.status, FalconStatus::kConverged);
  EXPECT_GT(cost_sum(ev, without.trajectory), 10.0 * cost_sum(ev, with.trajectory));
}

// A budget no plan can keep (the delta-v spent is >= 0, the bound is -0.5):
// the penalised model becomes stationary while the budget stays violated,
// the multipliers and weight rise to w_max, and FALCON reports the game
// locally infeasible, naming the row, instead of iterating to the limit.
// With either multiplier update.
TEST(FalconNonlinear, AnImpossibleBudgetIsReportedInfeasible) {
  const Game game = crossing_game_with_budget(-0.5);
  for (const MultiplierUpdate update : kBothUpdates) {
    const FalconResult r = solve_with_update(game, update, 300);
    EXPECT_EQ(r.status, FalconStatus::kInfeasible) << r.message;
    EXPECT_LT(r.iterations, 300);
    EXPECT_GT(r.final_infeasibility, 0.4);  // the budget cannot be met by 0.5
    EXPECT_NE(r.message.find("delta_v_budget over the horizon"), std::string::npos) << r.message;
  }
}

TEST(FalconNonlinear, ABudgetMissedByTensOfEpsFeasIsReportedInfeasible) {
  // Infeasible by 5e-4 = 50 eps_feas: once the weight is at w_max the
  // multiplier updates leave chi where it is.
  const Game game = crossing_game_with_budget(-5e-4);
  for (const MultiplierUpdate update : kBothUpdates) {
    const FalconResult r = solve_with_update(game, update, 300);
    EXPECT_EQ(r.status, FalconStatus::kInfeasible) << r.message;
    EXPECT_LT(r.iterations, 300);
    EXPECT_NEAR(r.final_infeasibility, 5e-4, 5e-5);
  }
}

TEST(FalconNonlinear, StartsFromAGivenPenaltyStateOfTheRightShapeOnly) {
  const Game game = crossing_game();
  FalconSettings settings;
  FalconSolver solver(game, settings);
  const FalconResult cold = solver.solve(zero_control_rollout(game));
  ASSERT_EQ(cold.status, FalconStatus::kConverged) << cold.message;
  ASSERT_TRUE(solver.fits(cold.penalty));
  ASSERT_GT(cold.penalty.mu.maxCoeff(), 0.0);  // the keep-out binds
  // From the equilibrium with its multipliers: the first iteration already
  // finds it stationary.
  const FalconResult warm = solver.solve(cold.trajectory, &cold.penalty);
  EXPECT_EQ(warm.status, FalconStatus::kConverged) << warm.message;
  EXPECT_LE(warm.iterations, 2);
  EXPECT_EQ(warm.log.front().penalty_weight, std::min(cold.penalty.weight, settings.scvx.w_max));
  PenaltyState wrong = cold.penalty;
  wrong.mu.conservativeResize(wrong.mu.size() + 1);
  EXPECT_FALSE(solver.fits(wrong));
  EXPECT_THROW(solver.solve(cold.trajectory, &wrong), std::invalid_argument);
  wrong = cold.penalty;
  wrong.mu(0) = -1.0;
  EXPECT_THROW(solver.solve(cold.trajectory, &wrong), std::invalid_argument);
}

TEST(FalconNonlinear, SubproblemFailuresAreRejectedStepsNotAborts) {
  const Game game = crossing_game();
  FalconSettings settings;
  settings.ipopt.max_iter = 1;  // every subproblem stops unsolved
  settings.scvx.max_iterations = 4;
  FalconSolver solver(game, settings);
  const FalconResult r = solver.solve(zero_control_rollout(game));
  EXPECT_EQ(r.status, FalconStatus::kMaxIterations);
  ASSERT_EQ(r.log.size(), 4u);
  double radius = settings.scvx.r_init;
  for (const auto& it : r.log) {
    EXPECT_FALSE(it.accepted);
    EXPECT_EQ(it.ipopt_status, NlpStatus::kMaxIterations);
    EXPECT_EQ(it.event, "subproblem max_iterations");
    EXPECT_DOUBLE_EQ(it.trust_radius, radius);  // shrinks after every failure
    radius /= settings.scvx.alpha1;
  }
  EXPECT_NE(r.message.find("no step accepted; last: subproblem max_iterations"), std::string::npos)
      << r.message;
}

// A rejected step is not solved again while the shrunk trust region still
// holds it (the same convex program on a smaller set containing its
// solution): the next subproblem's region cuts the rejected step, unless
// the multipliers moved in between (a new merit) or the radius is at r_min.
TEST(FalconNonlinear, ARejectedStepIsNotSolvedAgainInsideARegionThatStillHoldsIt) {
  int rejections_followed = 0;
  for (const FalconResult& r :
       {solve_with(crossing_game(), &FalconSettings::row_curvature, false, 100),
        solve_with(crossing_game_with_budget(2.5), &FalconSettings::row_curvature, true, 150)}) {
    for (std::size_t j = 0; j + 1 < r.log.size(); ++j) {
      const IterationRecord &rejected = r.log[j], &next = r.log[j + 1];
      if (rejected.accepted || !succeeded(rejected.ipopt_status) || next.merit != rejected.merit ||
          next.trust_radius <= FalconSettings{}.scvx.r_min)
        continue;
      ++rejections_followed;
      const double step = rejected.trust_region_usage * rejected.trust_radius;
      EXPECT_GE(step, 0.99 * next.trust_radius) << "iteration " << rejected.iteration << ": step "
                                                << step << ", next radius " << next.trust_radius;
      EXPECT_NE(next.predicted_reduction, rejected.predicted_reduction);
    }
  }
  EXPECT_GT(rejections_followed, 0);
}

TEST(Scvx, AcceptanceRatioAndTrustRegion) {
  ScvxSettings s;
  EXPECT_DOUBLE_EQ(acceptance_ratio(0.5, 1.0, 1e-9), 0.5);
  // A prediction within the noise carries no information: accepted unless
  // the merit rose beyond the noise.
  EXPECT_DOUBLE_EQ(acceptance_ratio(-1e-12, -3e-10, 1e-9), 1.0);
  EXPECT_DOUBLE_EQ(acceptance_ratio(2e-10, 5e-10, 1e-9), 1.0);
  EXPECT_LT(acceptance_ratio(-0.1, 1e-20, 1e-9), s.rho0);
  EXPECT_DOUBLE_EQ(updated_trust_radius(1.0, 0.1, s), 0.5);  // rho < rho1: shrink
  EXPECT_DOUBLE_EQ(updated_trust_radius(1.0, 0.5, s), 1.0);  // keep
  EXPECT_DOUBLE_EQ(updated_trust_radius(1.0, 0.8, s), 3.0);  // rho >= rho2: grow
  EXPECT_DOUBLE_EQ(updated_trust_radius(9.0, 0.9, s), s.r_max);
  EXPECT_DOUBLE_EQ(updated_trust_radius(1.5e-8, -1.0, s), s.r_min);
}

TEST(Scvx, MultiplierScheduleFollowsScvxStar) {
  ScvxSettings s;
  DualUpdateSchedule schedule;
  EXPECT_TRUE(schedule.due(1e6));  // delta starts infinite
  schedule.advance(2.0, s);
  EXPECT_DOUBLE_EQ(schedule.delta(), 2.0);  // first time: |dJ|
  EXPECT_FALSE(schedule.due(2.5));
  EXPECT_TRUE(schedule.due(1.0));
  schedule.advance(1.0, s);
  EXPECT_DOUBLE_EQ(schedule.delta(), 1.8);  // then gamma delta

  std::vector<Eigen::MatrixXd> lambda{Eigen::MatrixXd::Zero(2, 1)};
  Eigen::VectorXd mu(3);
  mu << 0.0, 1.0, 5.0;
  double w = 100.0;
  Eigen::VectorXd h(3);
  h << 0.01, -0.02, -0.01;
  update_multipliers(lambda, mu, w, {(Eigen::MatrixXd(2, 1) << 0.1, -0.2).finished()}, h, s);
  EXPECT_DOUBLE_EQ(lambda[0](0), 10.0);
  EXPECT_DOUBLE_EQ(lambda[0](1), -20.0);
  EXPECT_DOUBLE_EQ(mu(0), 1.0);
  EXPECT_DOUBLE_EQ(mu(1), 0.0);  // max(0, 1 - 2)
  EXPECT_DOUBLE_EQ(mu(2), 4.0);
  EXPECT_DOUBLE_EQ(w, 200.0);
  // P = lambda'g + w/2 |g|^2 + mu'h+ + w/2 |h+|^2
  const double P =
      penalty_value(lambda, mu, 2.0, {(Eigen::MatrixXd(2, 1) << 1.0, 0.5).finished()}, h);
  EXPECT_DOUBLE_EQ(P, 10.0 - 10.0 + 1.0 * 1.25 + 1.0 * 0.01 + 1.0 * 1e-4);

  // The subproblem's multipliers: lambda + w xi and max(0, nu).
  adopt_subproblem_multipliers(lambda, mu, w, {(Eigen::MatrixXd(2, 1) << 0.01, 0.02).finished()},
                               (Eigen::VectorXd(3) << 3.0, -1e-12, 0.5).finished(), s);
  EXPECT_DOUBLE_EQ(lambda[0](0), 12.0);
  EXPECT_DOUBLE_EQ(lambda[0](1), -16.0);
  EXPECT_DOUBLE_EQ(mu(0), 3.0);
  EXPECT_DOUBLE_EQ(mu(1), 0.0);
  EXPECT_DOUBLE_EQ(mu(2), 0.5);
  EXPECT_DOUBLE_EQ(w, 400.0);
}

// An indefinite own-block Hessian is shifted to PSD by -lambda_min I, for a
// block the subproblem decomposes in its fixed-size workspace (at most 64
// rows) and for a larger one: one player of n states with one negative cost
// weight and n / 2 controls, knot 0's block [x_0, u_0] read back through
// Ipopt's Hessian callback.
TEST(ConvexSubproblem, AnIndefiniteOwnBlockIsShiftedToPsdAtEverySize) {
  for (const int n : {4, 80}) {  // blocks of 6 and 120 rows
    const int m = n / 2;
    const double dt = 0.5;
    Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(n, n);
    Q(0, 0) = -1.0;
    const test::LqPlayer player{Eigen::MatrixXd::Zero(n, n),
                                Eigen::MatrixXd::Identity(n, m),
                                Q,
                                2.0 * Eigen::MatrixXd::Identity(m, m),
                                Eigen::MatrixXd::Identity(n, n),
                                Eigen::VectorXd::Ones(n),
                                Eigen::VectorXd::Zero(n)};
    const Game game = test::make_lq_game({player}, 2, dt);
    GameEvaluator evaluator(game);
    ConvexSubproblem sub(evaluator);
    PenaltyState penalty;
    penalty.lambda.push_back(Eigen::MatrixXd::Zero(n, 2));
    sub.set_penalty(penalty);
    ASSERT_TRUE(sub.linearize(zero_control_rollout(game)));
    Eigen::VectorXd z(sub.variable_count());
    sub.initial_point(z);
    std::vector<double> values(static_cast<std::size_t>(sub.hessian_pattern().size()));
    sub.hessian_values(z, 1.0, Eigen::VectorXd::Zero(sub.constraint_count()), values.data());
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n + m, n + m);
    const SparsityPattern& pattern = sub.hessian_pattern();
    for (int e = 0; e < pattern.size(); ++e) {
      const int r = pattern.rows[e], c = pattern.cols[e];
      if (r >= n + m || c >= n + m) continue;  // knot 0's block: the first n + m variables
      H(r, c) += values[e];
      if (r != c) H(c, r) += values[e];
    }
    // dt diag(Q, R) has the smallest eigenvalue -dt: shifted by dt.
    Eigen::MatrixXd expected = Eigen::MatrixXd::Zero(n + m, n + m);
    expected.topLeftCorner(n, n) = dt * Q;
    expected.bottomRightCorner(m, m) = dt * 2.0 * Eigen::MatrixXd::Identity(m, m);
    expected.diagonal().array() += dt;
    EXPECT_LT((H - expected).cwiseAbs().maxCoeff(), 1e-12) << "n = " << n;
  }
}

}  // namespace
}  // namespace wolf
