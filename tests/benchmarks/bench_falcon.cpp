// FALCON speed on the size the paper's games have: 2 spacecraft (12 states +
// 6 controls each) x 31 knots (30 intervals of 1 s), coupled quadratic costs
// and a shared continuous-time keep-out constraint.
//   build/tests/benchmarks/bench_falcon --benchmark_repetitions=5
// Reports: one convex subproblem solved by Ipopt (with its iteration count),
// one sparse LDL' factorisation of the same subproblem's KKT matrix (the
// linear algebra alone), the linearisation, and one full FALCON solve.
#include <benchmark/benchmark.h>

#include <Eigen/SparseCholesky>
#include <numbers>

#include "wolf/dynamics/spacecraft_model.hpp"
#include "wolf/falcon/falcon_solver.hpp"
#include "wolf/game/keep_out.hpp"
#include "wolf/game/quadratic_cost.hpp"

namespace wolf {
namespace {

Game spacecraft_game() {
  KeplerElements el;
  el.semi_major_axis_m = 6878137.0;
  el.inclination_rad = 97.4 * std::numbers::pi / 180.0;
  const ChiefOrbit chief(el);
  const Eigen::Matrix3d J = Eigen::Vector3d(10.0, 12.0, 8.0).asDiagonal();
  Game game;
  game.intervals = 30;
  game.dt_s = 1.0;
  Eigen::VectorXd scale(12);
  scale << 10, 10, 10, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.01, 0.01, 0.01;
  for (int i = 0; i < 2; ++i) {
    Player p;
    p.name = i == 0 ? "chaser" : "target";
    p.model = std::shared_ptr<DynamicsModel>(make_spacecraft_model(chief, {100.0, J}));
    p.x0 = Eigen::VectorXd::Zero(12);
    p.x0.head<3>() << (i == 0 ? -20.0 : 5.0), (i == 0 ? -40.0 : 10.0), 0.0;
    p.control_norm_bounds = {{0, 3, 1.0}, {3, 3, 0.1}};
    p.state_norm_bounds = {{6, 3, 1.0}};
    p.state_scale = scale;
    game.players.push_back(p);
  }
  const JointLayout layout(game.players);
  for (int i = 0; i < 2; ++i) {
    Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(24, 24), Qf = Eigen::MatrixXd::Zero(24, 24);
    const int me = 12 * i, other = 12 * (1 - i);
    // Chaser closes the gap; target holds its station; both damp rates.
    for (int a = 0; a < 3; ++a) {
      if (i == 0) {
        Q(me + a, me + a) = Q(other + a, other + a) = 1e-2;
        Q(me + a, other + a) = Q(other + a, me + a) = -1e-2;
      } else {
        Q(me + a, me + a) = 1e-2;
      }
      Q(me + 9 + a, me + 9 + a) = 10.0;
      Q(me + 6 + a, me + 6 + a) = 0.1;
    }
    Qf = 10.0 * Q;
    Eigen::VectorXd ref = Eigen::VectorXd::Zero(24);
    if (i == 1) ref.segment<3>(me) << 5.0, 10.0, 0.0;
    game.players[i].costs.push_back(std::make_shared<QuadraticCost>(
        layout, i, Q, Eigen::VectorXd::Constant(6, 1.0).asDiagonal(), Qf, ref));
  }
  Constraint keep_out;
  keep_out.name = "keep_out";
  keep_out.function = std::make_shared<KeepOutConstraint>(layout, 0, 0, 1, 0, 3, 5.0);
  keep_out.continuous_time = true;
  game.constraints.push_back(keep_out);
  game.finalize();
  return game;
}

// Zero multipliers and the default weight, as at FALCON's first iteration.
PenaltyState initial_penalty(const GameEvaluator& ev) {
  PenaltyState penalty;
  for (int i = 0; i < 2; ++i) penalty.lambda.push_back(Eigen::MatrixXd::Zero(12, 30));
  penalty.mu = Eigen::VectorXd::Zero(ev.inequality_rows());
  return penalty;
}

void BM_Linearize(benchmark::State& state) {
  const Game game = spacecraft_game();
  GameEvaluator ev(game);
  ConvexSubproblem sub(ev);
  const GameTrajectory z = zero_control_rollout(game);
  for (auto _ : state) benchmark::DoNotOptimize(sub.linearize(z));
}
BENCHMARK(BM_Linearize)->Unit(benchmark::kMillisecond);

// state.range(0) = 1: Ipopt with the Mehrotra predictor-corrector.
void BM_Subproblem(benchmark::State& state) {
  const Game game = spacecraft_game();
  GameEvaluator ev(game);
  ConvexSubproblem sub(ev);
  const PenaltyState penalty = initial_penalty(ev);
  sub.set_penalty(penalty);
  sub.set_trust_radius(1.0);
  sub.linearize(zero_control_rollout(game));
  IpoptOptions options;
  options.mehrotra = state.range(0) == 1;
  IpoptSolver ipopt(options);
  int iterations = 0;
  for (auto _ : state) {
    const NlpResult r = ipopt.solve(sub);
    if (!succeeded(r.status)) state.SkipWithError(to_string(r.status));
    iterations = r.iterations;
  }
  state.counters["variables"] = sub.variable_count();
  state.counters["ipopt_iterations"] = iterations;
}
BENCHMARK(BM_Subproblem)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_KktFactorisation(benchmark::State& state) {
  const Game game = spacecraft_game();
  GameEvaluator ev(game);
  ConvexSubproblem sub(ev);
  const PenaltyState penalty = initial_penalty(ev);
  sub.set_penalty(penalty);
  sub.linearize(zero_control_rollout(game));
  const int n = sub.variable_count(), m = sub.constraint_count();
  Eigen::VectorXd z(n);
  sub.initial_point(z);
  const Eigen::VectorXd lambda = Eigen::VectorXd::Constant(m, 0.1);
  std::vector<Eigen::Triplet<double>> t;
  std::vector<double> hv(sub.hessian_pattern().size()), jv(sub.jacobian_pattern().size());
  sub.hessian_values(z, 1.0, lambda, hv.data());
  sub.jacobian_values(z, jv.data());
  for (int e = 0; e < sub.hessian_pattern().size(); ++e) {
    const int r = sub.hessian_pattern().rows[e], c = sub.hessian_pattern().cols[e];
    t.emplace_back(r, c, hv[e] + (r == c ? 1.0 : 0.0));  // + barrier-like diagonal
  }
  for (int e = 0; e < sub.jacobian_pattern().size(); ++e)
    t.emplace_back(n + sub.jacobian_pattern().rows[e], sub.jacobian_pattern().cols[e], jv[e]);
  for (int r = 0; r < m; ++r) t.emplace_back(n + r, n + r, -1e-8);
  Eigen::SparseMatrix<double> K(n + m, n + m);
  K.setFromTriplets(t.begin(), t.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower> ldlt;
  ldlt.analyzePattern(K);
  for (auto _ : state) {
    ldlt.factorize(K);
    benchmark::DoNotOptimize(ldlt.info());
  }
  state.counters["kkt_dim"] = n + m;
}
BENCHMARK(BM_KktFactorisation)->Unit(benchmark::kMillisecond);

void BM_FullSolve(benchmark::State& state) {
  const Game game = spacecraft_game();
  FalconSolver solver(game, FalconSettings{});
  int iterations = 0, ipopt_iterations = 0;
  for (auto _ : state) {
    const FalconResult r = solver.solve(zero_control_rollout(game));
    if (r.status != FalconStatus::kConverged) state.SkipWithError(r.message.c_str());
    iterations = r.iterations;
    ipopt_iterations = r.ipopt_iterations;
  }
  state.counters["scp_iterations"] = iterations;
  state.counters["ipopt_iterations"] = ipopt_iterations;
}
BENCHMARK(BM_FullSolve)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace wolf

BENCHMARK_MAIN();
