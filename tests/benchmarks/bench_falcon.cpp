// FALCON speed on the size the paper's games have: 2 spacecraft (12 states +
// 6 controls each) x 31 knots (30 intervals of 1 s), coupled quadratic costs
// and a shared continuous-time keep-out constraint.
//   build/tests/benchmarks/bench_falcon --benchmark_repetitions=5
// Reports: one convex subproblem solved by Ipopt (with its iteration count;
// MUMPS or WOLF's sparse LDL' as the linear solver), one factorisation of
// the same subproblem's KKT matrix by Eigen's simplicial LDL' and by WOLF's
// (the linear algebra alone), the linearisation, and one full FALCON solve.
#include <benchmark/benchmark.h>

#include <Eigen/SparseCholesky>
#include <algorithm>
#include <chrono>
#include <numbers>

#include "wolf/dynamics/spacecraft_model.hpp"
#include "wolf/falcon/falcon_solver.hpp"
#include "wolf/game/quadratic_cost.hpp"
#include "wolf/games/keep_out/constraint.hpp"
#include "wolf/nlp/sparse_ldl.hpp"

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

// state.range(0) = 1: Ipopt with the Mehrotra predictor-corrector;
// state.range(1): 0 the sparse LDL' (ipopt_solver.hpp LinearSolver), 1 MUMPS.
LinearSolver linear_solver(const benchmark::State& state) {
  return state.range(1) == 1 ? LinearSolver::kMumps : LinearSolver::kLdl;
}

struct Kkt;

// Times one factorisation of the subproblem's KKT matrix with WOLF's LDL'.
class KktFloor {
 public:
  KktFloor();
  // The median of `samples` timed factorisations [s].
  double seconds(int samples);

 private:
  explicit KktFloor(const Kkt& k);
  std::vector<double> values_;
  ldl::SparseLdl ldl_;
};

double median(std::vector<double> v) {
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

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
  options.linear_solver = linear_solver(state);
  IpoptSolver ipopt(options);
  KktFloor floor;
  int iterations = 0;
  std::vector<double> ratios;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    const NlpResult r = ipopt.solve(sub);
    const double solve_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!succeeded(r.status)) state.SkipWithError(to_string(r.status));
    iterations = r.iterations;
    // The subproblem against its linear-algebra floor: (time of the solve) /
    // (Ipopt iterations x one factorisation of its KKT matrix with WOLF's
    // LDL', the median of 5 timed right after it). Each solve is paired with
    // its own floor: a shared machine's speed drifts between measurements
    // taken seconds apart.
    state.PauseTiming();
    ratios.push_back(solve_s / (iterations * floor.seconds(5)));
    state.ResumeTiming();
  }
  state.counters["variables"] = sub.variable_count();
  state.counters["ipopt_iterations"] = iterations;
  state.counters["floor_ratio"] = median(ratios);  // over the benchmark's iterations
}
BENCHMARK(BM_Subproblem)->ArgsProduct({{0, 1}, {0, 1}})->Unit(benchmark::kMillisecond);

// The subproblem's KKT matrix at a barrier-like point, as triplets of its
// lower triangle in Ipopt's layout (x, slacks s of the inequality rows, then
// the rows): [H + I, 0, J_e', J_i'; 0, I, 0, -I; J_e, 0, -delta_c I, 0;
// J_i, -I, 0, -delta_c I].
struct Kkt {
  int n = 0;
  std::vector<int> rows, cols;
  std::vector<double> values;
};

Kkt subproblem_kkt(double delta_c) {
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
  std::vector<double> hv(sub.hessian_pattern().size()), jv(sub.jacobian_pattern().size());
  sub.hessian_values(z, 1.0, lambda, hv.data());
  sub.jacobian_values(z, jv.data());
  Eigen::VectorXd xl(n), xu(n), gl(m), gu(m);
  sub.bounds(xl, xu, gl, gu);
  std::vector<int> slack(m, -1);  // slack index of each inequality row
  int slacks = 0;
  for (int r = 0; r < m; ++r)
    if (gl[r] != gu[r]) slack[r] = n + slacks++;
  const int rows0 = n + slacks;  // first row index
  Kkt k;
  k.n = rows0 + m;
  auto add = [&k](int r, int c, double v) {
    k.rows.push_back(r), k.cols.push_back(c), k.values.push_back(v);
  };
  for (int e = 0; e < sub.hessian_pattern().size(); ++e) {
    const int r = sub.hessian_pattern().rows[e], c = sub.hessian_pattern().cols[e];
    add(r, c, hv[e] + (r == c ? 1.0 : 0.0));  // + barrier-like diagonal
  }
  for (int i = 0; i < n; ++i) add(i, i, 0.0);  // Ipopt's structural diagonal
  for (int i = n; i < rows0; ++i) add(i, i, 1.0);
  for (int e = 0; e < sub.jacobian_pattern().size(); ++e)
    add(rows0 + sub.jacobian_pattern().rows[e], sub.jacobian_pattern().cols[e], jv[e]);
  for (int r = 0; r < m; ++r) {
    if (slack[r] >= 0) add(rows0 + r, slack[r], -1.0);
    add(rows0 + r, rows0 + r, -delta_c);
  }
  return k;
}

// Eigen's simplicial LDL' (AMD order, no pivoting; needs delta_c > 0).
void BM_KktFactorisation(benchmark::State& state) {
  const Kkt k = subproblem_kkt(1e-8);
  std::vector<Eigen::Triplet<double>> t;
  for (std::size_t e = 0; e < k.rows.size(); ++e) t.emplace_back(k.rows[e], k.cols[e], k.values[e]);
  Eigen::SparseMatrix<double> K(k.n, k.n);
  K.setFromTriplets(t.begin(), t.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower> ldlt;
  ldlt.analyzePattern(K);
  for (auto _ : state) {
    ldlt.factorize(K);
    benchmark::DoNotOptimize(ldlt.info());
  }
  state.counters["kkt_dim"] = k.n;
  state.counters["factor_nonzeros"] =
      static_cast<double>(ldlt.matrixL().nestedExpression().nonZeros());
}
BENCHMARK(BM_KktFactorisation)->Unit(benchmark::kMillisecond);

KktFloor::KktFloor() : KktFloor(subproblem_kkt(0.0)) {}

KktFloor::KktFloor(const Kkt& k) : values_(k.values), ldl_(k.n, k.rows, k.cols) {}

double KktFloor::seconds(int samples) {
  std::vector<double> times;
  for (int i = 0; i < samples; ++i) {
    const auto start = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(ldl_.factorize(values_));
    times.push_back(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  return median(times);
}

// WOLF's KKT order (sparse_ldl.hpp) on the unregularised matrix.
void BM_KktFactorisationLdl(benchmark::State& state) {
  const Kkt k = subproblem_kkt(0.0);
  ldl::SparseLdl ldl(k.n, k.rows, k.cols);
  for (auto _ : state) {
    const ldl::FactorInfo info = ldl.factorize(k.values);
    if (info.status != ldl::FactorStatus::kOk) state.SkipWithError("singular factorisation");
  }
  state.counters["kkt_dim"] = k.n;
  state.counters["factor_nonzeros"] = static_cast<double>(ldl.factor_nonzeros());
}
BENCHMARK(BM_KktFactorisationLdl)->Unit(benchmark::kMillisecond);

// state.range(0): 0 the sparse LDL', 1 MUMPS.
void BM_FullSolve(benchmark::State& state) {
  const Game game = spacecraft_game();
  FalconSettings settings;
  settings.ipopt.linear_solver = state.range(0) == 1 ? LinearSolver::kMumps : LinearSolver::kLdl;
  FalconSolver solver(game, settings);
  int iterations = 0, ipopt_iterations = 0;
  double solve_s = 0.0;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    const FalconResult r = solver.solve(zero_control_rollout(game));
    solve_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (r.status != FalconStatus::kConverged) state.SkipWithError(r.message.c_str());
    iterations = r.iterations;
    ipopt_iterations = r.ipopt_iterations;
  }
  state.counters["scp_iterations"] = iterations;
  state.counters["ipopt_iterations"] = ipopt_iterations;
  state.counters["ms_per_scp_iteration"] =
      1e3 * solve_s / static_cast<double>(state.iterations()) / iterations;
}
BENCHMARK(BM_FullSolve)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace wolf

BENCHMARK_MAIN();
