// Ipopt adapter on problems with known answers: an equality- and
// inequality-constrained QP (KKT point and multiplier signs), a warm start,
// an infeasible QP, a rank-deficient one, each with both linear solvers
// (MUMPS and the sparse LDL'), a larger QP on which the two take the same
// iterates, an unknown option, an exception inside a callback, and the time
// limit on wall time.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <thread>

#include "wolf/nlp/ipopt_solver.hpp"

namespace wolf {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// min 0.5 |x - c|^2  s.t.  x0 + x1 = 1,  x0 - x1 <= upper.
class SmallQp : public SparseNlp {
 public:
  SmallQp(Eigen::Vector2d c, double upper) : c_(c), upper_(upper) {
    jac_.add(0, 0);
    jac_.add(0, 1);
    jac_.add(1, 0);
    jac_.add(1, 1);
    hess_.add(0, 0);
    hess_.add(1, 1);
  }
  int variable_count() const override { return 2; }
  int constraint_count() const override { return 2; }
  void bounds(VecOut xl, VecOut xu, VecOut gl, VecOut gu) const override {
    xl.setConstant(-kInf);
    xu.setConstant(kInf);
    gl << 1.0, -kInf;
    gu << 1.0, upper_;
  }
  void initial_point(VecOut x) const override { x.setZero(); }
  double objective(const Vec& x) override { return 0.5 * (x - c_).squaredNorm(); }
  void gradient(const Vec& x, VecOut g) override { g = x - c_; }
  void constraints(const Vec& x, VecOut g) override { g << x(0) + x(1), x(0) - x(1); }
  const SparsityPattern& jacobian_pattern() const override { return jac_; }
  void jacobian_values(const Vec&, double* v) override {
    v[0] = 1.0;
    v[1] = 1.0;
    v[2] = 1.0;
    v[3] = -1.0;
  }
  const SparsityPattern& hessian_pattern() const override { return hess_; }
  void hessian_values(const Vec&, double f, const Vec&, double* v) override { v[0] = v[1] = f; }
  bool constraints_linear() const override { return true; }

 protected:
  Eigen::Vector2d c_;
  double upper_;
  SparsityPattern jac_, hess_;
};

class IpoptSolverWith : public ::testing::TestWithParam<LinearSolver> {
 protected:
  static IpoptOptions options() {
    IpoptOptions o;
    o.linear_solver = GetParam();
    return o;
  }
};

INSTANTIATE_TEST_SUITE_P(LinearSolvers, IpoptSolverWith,
                         ::testing::Values(LinearSolver::kMumps, LinearSolver::kLdl),
                         [](const auto& info) {
                           return info.param == LinearSolver::kMumps ? "mumps" : "ldl";
                         });

TEST_P(IpoptSolverWith, QpWithKnownKktPoint) {
  // Unconstrained optimum (2, 0) violates x0 - x1 <= 0.5; the KKT point is
  // x = (0.75, 0.25) with multipliers lambda_eq = 0.5, lambda_ineq = 0.75 (>= 0).
  SmallQp qp(Eigen::Vector2d(2.0, 0.0), 0.5);
  IpoptSolver solver(options());
  const NlpResult r = solver.solve(qp);
  ASSERT_EQ(r.status, NlpStatus::kSolved);
  EXPECT_NEAR(r.x(0), 0.75, 1e-8);
  EXPECT_NEAR(r.x(1), 0.25, 1e-8);
  EXPECT_NEAR(r.lambda(0), 0.5, 1e-7);
  EXPECT_NEAR(r.lambda(1), 0.75, 1e-7);
  EXPECT_NEAR(r.objective, 0.5 * (1.25 * 1.25 + 0.25 * 0.25), 1e-8);
  EXPECT_GT(r.iterations, 0);
}

// A QP with bounds, solved cold, then warm from the solution of a nearby QP
// (c moved by 1e-3): the same KKT point to the tolerance, in fewer
// iterations; a point of another size is ignored (cold start).
class BoundedQp final : public SmallQp {
 public:
  using SmallQp::SmallQp;
  void bounds(VecOut xl, VecOut xu, VecOut gl, VecOut gu) const override {
    SmallQp::bounds(xl, xu, gl, gu);
    xl.setConstant(0.1);
    xu.setConstant(0.7);
  }
};

TEST_P(IpoptSolverWith, WarmStartFromANearbySolutionReachesTheSamePointFaster) {
  IpoptSolver solver(options());
  BoundedQp nearby(Eigen::Vector2d(2.001, 0.0), 0.5);
  const NlpResult previous = solver.solve(nearby);
  ASSERT_EQ(previous.status, NlpStatus::kSolved);
  ASSERT_EQ(previous.z_lower.size(), 2);
  ASSERT_EQ(previous.z_upper.size(), 2);
  // The KKT point is (0.7, 0.3): x0 at its upper bound, the inequality
  // x0 - x1 <= 0.5 inactive.
  EXPECT_NEAR(previous.x(0), 0.7, 1e-7);
  EXPECT_GT(previous.z_upper(0), 0.1);

  BoundedQp qp(Eigen::Vector2d(2.0, 0.0), 0.5);
  const NlpResult cold = solver.solve(qp);
  const NlpResult warm = solver.solve(qp, &previous);
  ASSERT_EQ(cold.status, NlpStatus::kSolved);
  ASSERT_EQ(warm.status, NlpStatus::kSolved);
  EXPECT_LT((warm.x - cold.x).norm(), 1e-7);
  EXPECT_LT((warm.lambda - cold.lambda).norm(), 1e-6);
  EXPECT_LT((warm.z_upper - cold.z_upper).norm(), 1e-6);
  EXPECT_LT(warm.iterations, cold.iterations);

  NlpResult other = previous;
  other.x = Eigen::VectorXd::Zero(3);
  const NlpResult ignored = solver.solve(qp, &other);
  EXPECT_EQ(ignored.iterations, cold.iterations);  // a cold start, the same iterates
  EXPECT_EQ(ignored.x, cold.x);
}

// Adds 0 <= x <= 0.2, which contradicts x0 + x1 = 1.
class InfeasibleQp final : public SmallQp {
 public:
  InfeasibleQp() : SmallQp(Eigen::Vector2d(2.0, 0.0), 0.5) {}
  void bounds(VecOut xl, VecOut xu, VecOut gl, VecOut gu) const override {
    SmallQp::bounds(xl, xu, gl, gu);
    xl.setZero();
    xu.setConstant(0.2);
  }
};

TEST_P(IpoptSolverWith, InfeasibleQpIsReportedNotThrown) {
  InfeasibleQp qp;
  IpoptSolver solver(options());
  const NlpResult r = solver.solve(qp);
  EXPECT_FALSE(succeeded(r.status));
  EXPECT_EQ(r.status, NlpStatus::kInfeasible) << to_string(r.status);
}

// min 0.5 |x - c|^2 over R^3 s.t. x0 + x1 + x2 = 1, stated twice: a
// rank-deficient Jacobian, whose KKT matrix is singular until Ipopt
// regularises the rows (the LDL' reports the singular pivot, as MA27 does).
// Solution x = c - t (1, 1, 1), t = (sum c - 1) / 3; only the multipliers'
// sum, t, is determined.
class RepeatedRowQp final : public SparseNlp {
 public:
  RepeatedRowQp() {
    for (int r = 0; r < 2; ++r)
      for (int c = 0; c < 3; ++c) jac_.add(r, c);
    for (int i = 0; i < 3; ++i) hess_.add(i, i);
  }
  static Eigen::Vector3d c() { return {2.0, 0.0, 1.0}; }
  int variable_count() const override { return 3; }
  int constraint_count() const override { return 2; }
  void bounds(VecOut xl, VecOut xu, VecOut gl, VecOut gu) const override {
    xl.setConstant(-kInf);
    xu.setConstant(kInf);
    gl.setOnes();
    gu.setOnes();
  }
  void initial_point(VecOut x) const override { x.setZero(); }
  double objective(const Vec& x) override { return 0.5 * (x - c()).squaredNorm(); }
  void gradient(const Vec& x, VecOut g) override { g = x - c(); }
  void constraints(const Vec& x, VecOut g) override { g.setConstant(x.sum()); }
  const SparsityPattern& jacobian_pattern() const override { return jac_; }
  void jacobian_values(const Vec&, double* v) override { std::fill(v, v + 6, 1.0); }
  const SparsityPattern& hessian_pattern() const override { return hess_; }
  void hessian_values(const Vec&, double f, const Vec&, double* v) override {
    v[0] = v[1] = v[2] = f;
  }
  bool constraints_linear() const override { return true; }

 private:
  SparsityPattern jac_, hess_;
};

TEST_P(IpoptSolverWith, ARankDeficientJacobianIsRegularised) {
  RepeatedRowQp qp;
  IpoptSolver solver(options());
  const NlpResult r = solver.solve(qp);
  ASSERT_TRUE(succeeded(r.status)) << to_string(r.status);
  const double t = (RepeatedRowQp::c().sum() - 1.0) / 3.0;
  EXPECT_LT((r.x - (RepeatedRowQp::c().array() - t).matrix()).norm(), 1e-7);
  EXPECT_NEAR(r.lambda.sum(), t, 1e-6);
}

// A discretised control problem: states x_i and inputs u_i (200 each),
// x_{i+1} = x_i + u_{input(i)}, |u_i| <= 0.05, tracking cos(0.05 i) with a
// coupled quadratic cost. The inputs are numbered i or, reversed, 198 - i
// (u_199 unused): the same problem in another pattern of the same size.
class ChainQp final : public SparseNlp {
 public:
  static constexpr int kN = 200;
  explicit ChainQp(bool reversed_inputs = false) : reversed_(reversed_inputs) {
    for (int i = 0; i + 1 < kN; ++i) jac_.add(i, i), jac_.add(i, i + 1), jac_.add(i, input(i));
    for (int i = 0; i < 2 * kN; ++i) {
      hess_.add(i, i);
      if (i > 0 && i < kN) hess_.add(i, i - 1);
    }
  }
  int variable_count() const override { return 2 * kN; }
  int constraint_count() const override { return kN - 1; }
  void bounds(VecOut xl, VecOut xu, VecOut gl, VecOut gu) const override {
    xl.head(kN).setConstant(-kInf);
    xu.head(kN).setConstant(kInf);
    xl.tail(kN).setConstant(-0.05);
    xu.tail(kN).setConstant(0.05);
    gl.setZero();
    gu.setZero();
  }
  void initial_point(VecOut x) const override { x.setZero(); }
  double objective(const Vec& z) override {
    double f = 0.0;
    for (int i = 0; i < kN; ++i) {
      f += std::pow(z(i) - std::cos(0.05 * i), 2) + 0.1 * z(kN + i) * z(kN + i);
      if (i > 0) f -= 0.5 * z(i) * z(i - 1);
    }
    return f;
  }
  void gradient(const Vec& z, VecOut g) override {
    for (int i = 0; i < kN; ++i) {
      g(i) = 2.0 * (z(i) - std::cos(0.05 * i));
      if (i > 0) g(i) -= 0.5 * z(i - 1);
      if (i + 1 < kN) g(i) -= 0.5 * z(i + 1);
      g(kN + i) = 0.2 * z(kN + i);
    }
  }
  void constraints(const Vec& z, VecOut g) override {
    for (int i = 0; i + 1 < kN; ++i) g(i) = z(i + 1) - z(i) - z(input(i));
  }
  const SparsityPattern& jacobian_pattern() const override { return jac_; }
  void jacobian_values(const Vec&, double* v) override {
    for (int i = 0; i + 1 < kN; ++i) v[3 * i] = -1.0, v[3 * i + 1] = 1.0, v[3 * i + 2] = -1.0;
  }
  const SparsityPattern& hessian_pattern() const override { return hess_; }
  void hessian_values(const Vec&, double f, const Vec&, double* v) override {
    for (int e = 0; e < hess_.size(); ++e) {
      const int r = hess_.rows[e];
      v[e] = f * (r != hess_.cols[e] ? -0.5 : r < kN ? 2.0 : 0.2);
    }
  }
  bool constraints_linear() const override { return true; }
  int input(int i) const { return kN + (reversed_ ? kN - 2 - i : i); }

 private:
  bool reversed_;
  SparsityPattern jac_, hess_;
};

TEST(IpoptSolver, BothLinearSolversTakeTheSameIterates) {
  ChainQp qp;
  IpoptOptions mumps, ldl;
  ldl.linear_solver = LinearSolver::kLdl;
  const NlpResult a = IpoptSolver(mumps).solve(qp);
  const NlpResult b = IpoptSolver(ldl).solve(qp);
  ASSERT_EQ(a.status, NlpStatus::kSolved);
  ASSERT_EQ(b.status, NlpStatus::kSolved);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_LT((a.x - b.x).lpNorm<Eigen::Infinity>(), 1e-9);
  EXPECT_LT((a.lambda - b.lambda).lpNorm<Eigen::Infinity>(), 1e-8);
  EXPECT_GT((b.x.tail(ChainQp::kN).array().abs() >= 0.05 - 1e-6).count(), 10);  // active bounds
}

// The LDL' keeps each pattern's analysis across solves: two patterns of
// the same size, solved in turn, each factorised with its own (a solve of
// one with the other's ordering or slots would not find the same optimum).
TEST(IpoptSolver, TheLdlKeepsEachPatternsOwnAnalysis) {
  ChainQp forward, reversed(true);
  IpoptOptions ldl;
  ldl.linear_solver = LinearSolver::kLdl;
  IpoptSolver solver(ldl);
  const NlpResult a = solver.solve(forward);
  const NlpResult b = solver.solve(reversed);
  const NlpResult again = solver.solve(forward);
  const NlpResult mumps = IpoptSolver(IpoptOptions{}).solve(reversed);
  ASSERT_EQ(a.status, NlpStatus::kSolved);
  ASSERT_EQ(b.status, NlpStatus::kSolved);
  ASSERT_EQ(again.status, NlpStatus::kSolved);
  EXPECT_EQ(again.iterations, a.iterations);
  EXPECT_EQ(again.x, a.x);  // the same arithmetic
  EXPECT_EQ(b.iterations, mumps.iterations);
  EXPECT_LT((b.x - mumps.x).lpNorm<Eigen::Infinity>(), 1e-9);
  constexpr int n = ChainQp::kN;
  EXPECT_LT((b.x.head(n) - a.x.head(n)).lpNorm<Eigen::Infinity>(), 1e-9);
  for (int i = 0; i + 1 < n; ++i) EXPECT_NEAR(b.x(reversed.input(i)), a.x(n + i), 1e-9) << i;
}

TEST(IpoptSolver, UnknownOptionIsAClearError) {
  IpoptOptions options;
  options.string_options.push_back({"no_such_option", "yes"});
  try {
    IpoptSolver solver(options);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "Ipopt rejected option 'no_such_option'");
  }
  IpoptOptions bad_value;
  bad_value.string_options.push_back({"mu_strategy", "sideways"});
  EXPECT_THROW(IpoptSolver{bad_value}, std::invalid_argument);
  // The initial barrier parameters have their own fields, positive.
  IpoptOptions twice;
  twice.numeric_options.push_back({"mu_init", 1e-3});
  EXPECT_THROW(IpoptSolver{twice}, std::invalid_argument);
  IpoptOptions zero_mu;
  zero_mu.warm_start_mu_init = 0.0;
  EXPECT_THROW(IpoptSolver{zero_mu}, std::invalid_argument);
}

// The barrier parameter a solve starts from is the options' (cold and warm
// alike): a warm start near the end of the central path (mu ~ tol / 10)
// takes fewer iterations than one that re-centres from 1e-4.
TEST(IpoptSolver, StartsFromTheConfiguredBarrierParameters) {
  BoundedQp nearby(Eigen::Vector2d(2.001, 0.0), 0.5), qp(Eigen::Vector2d(2.0, 0.0), 0.5);
  auto iterations = [&](double mu_init, double warm_mu_init, bool warm) {
    IpoptOptions o;
    o.mu_init = mu_init;
    o.warm_start_mu_init = warm_mu_init;
    IpoptSolver solver(o);
    const NlpResult previous = solver.solve(nearby);
    const NlpResult r = solver.solve(qp, warm ? &previous : nullptr);
    EXPECT_EQ(r.status, NlpStatus::kSolved);
    return r.iterations;
  };
  EXPECT_LT(iterations(0.1, 1e-9, true), iterations(0.1, 1e-4, true));
  EXPECT_NE(iterations(1e-3, 1e-9, false), iterations(0.1, 1e-9, false));
}

class ThrowingQp final : public SmallQp {
 public:
  ThrowingQp() : SmallQp(Eigen::Vector2d(2.0, 0.0), 0.5) {}
  double objective(const Vec&) override { throw std::runtime_error("model exploded"); }
};

TEST(IpoptSolver, ExceptionInACallbackBecomesAStatus) {
  ThrowingQp qp;
  IpoptSolver solver({});
  const NlpResult r = solver.solve(qp);
  EXPECT_EQ(r.status, NlpStatus::kEvaluationError);
  EXPECT_EQ(r.message, "model exploded");
}

// SmallQp whose objective takes 20 ms of wall time and no CPU time.
class SleepingQp final : public SmallQp {
 public:
  SleepingQp() : SmallQp(Eigen::Vector2d(2.0, 0.0), 0.5) {}
  double objective(const Vec& x) override {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    return SmallQp::objective(x);
  }
};

// Ipopt reads its clock through WOLF's Ipopt::CpuTime (the monotonic clock,
// ipopt_solver.cpp), not getrusage: a solve whose evaluations wait stops at
// the time limit although it uses almost no CPU time. With libipopt's own
// CpuTime it would solve.
TEST(IpoptSolver, TheTimeLimitIsOnWallTime) {
  SleepingQp qp;
  IpoptOptions options;
  options.max_wall_time_s = 0.01;
  IpoptSolver limited(options);
  EXPECT_EQ(limited.solve(qp).status, NlpStatus::kMaxCpuTime);
  IpoptSolver unlimited({});
  EXPECT_EQ(unlimited.solve(qp).status, NlpStatus::kSolved);
}

}  // namespace
}  // namespace wolf
