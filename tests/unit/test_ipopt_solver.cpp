// Ipopt adapter on problems with known answers: an equality- and
// inequality-constrained QP (KKT point and multiplier signs), a warm start,
// an infeasible QP, an unknown option, and an exception inside a callback.
#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>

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

TEST(IpoptSolver, QpWithKnownKktPoint) {
  // Unconstrained optimum (2, 0) violates x0 - x1 <= 0.5; the KKT point is
  // x = (0.75, 0.25) with multipliers lambda_eq = 0.5, lambda_ineq = 0.75 (>= 0).
  SmallQp qp(Eigen::Vector2d(2.0, 0.0), 0.5);
  IpoptSolver solver({});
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

TEST(IpoptSolver, WarmStartFromANearbySolutionReachesTheSamePointFaster) {
  IpoptSolver solver({});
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

TEST(IpoptSolver, InfeasibleQpIsReportedNotThrown) {
  InfeasibleQp qp;
  IpoptSolver solver({});
  const NlpResult r = solver.solve(qp);
  EXPECT_FALSE(succeeded(r.status));
  EXPECT_EQ(r.status, NlpStatus::kInfeasible) << to_string(r.status);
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

}  // namespace
}  // namespace wolf
