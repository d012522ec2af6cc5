// The paper's tightening theorem checked by sampling: random constraints and
// boxes whose tightened nominal is feasible stay feasible for every sampled
// deviation in the box; with H_max set too small a violating deviation exists.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include "wolf/games/keep_out/constraint.hpp"
#include "wolf/sim/sampled_disturbance.hpp"
#include "wolf/tube/tightening.hpp"

namespace wolf {
namespace {

// A smooth nonconvex test constraint with a known Hessian bound:
// C(x) = a + g'x + 0.5 x'Qx + b sin(k'x), |Hess| <= |Q|_2 + |b| |k|^2.
struct TestConstraint {
  double a, b;
  Eigen::VectorXd g, k;
  Eigen::MatrixXd Q;
  double value(const Eigen::VectorXd& x) const {
    return a + g.dot(x) + 0.5 * x.dot(Q * x) + b * std::sin(k.dot(x));
  }
  Eigen::VectorXd gradient(const Eigen::VectorXd& x) const {
    return g + Q * x + b * std::cos(k.dot(x)) * k;
  }
  double hessian_bound() const {
    return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Q).eigenvalues().cwiseAbs().maxCoeff() +
           std::abs(b) * k.squaredNorm();
  }
};

double uniform(SplitMix64& rng, double lo, double hi) {
  return lo + (hi - lo) * rng.uniform();
}

TEST(Tightening, TightenedFeasibleNominalsStayFeasibleUnderEverySampledDeviation) {
  SplitMix64 rng(2024);
  int robust_cases = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 2 + trial % 6;  // two agents' stacked deviations, small dimensions
    TestConstraint C;
    C.g = Eigen::VectorXd(n);
    C.k = Eigen::VectorXd(n);
    Eigen::MatrixXd M(n, n);
    for (int i = 0; i < n; ++i) {
      C.g(i) = uniform(rng, -1.0, 1.0);
      C.k(i) = uniform(rng, -0.5, 0.5);
      for (int j = 0; j < n; ++j) M(i, j) = uniform(rng, -1.0, 1.0);
    }
    C.Q = 0.5 * (M + M.transpose());  // indefinite in general
    C.b = uniform(rng, -0.3, 0.3);
    C.a = uniform(rng, -3.0, 0.0);
    Eigen::VectorXd x_star(n), gamma(n);
    for (int i = 0; i < n; ++i) {
      x_star(i) = uniform(rng, -1.0, 1.0);
      gamma(i) = uniform(rng, 0.0, 0.3);
    }
    const double t =
        tightened_constraint(C.value(x_star), C.gradient(x_star), gamma, C.hessian_bound());
    if (t > 0.0) continue;
    ++robust_cases;
    for (int s = 0; s < 500; ++s) {
      Eigen::VectorXd d(n);
      for (int i = 0; i < n; ++i)  // corners and interior points of the box
        d(i) = s % 2 == 0 ? (rng.uniform() < 0.5 ? -gamma(i) : gamma(i))
                          : uniform(rng, -gamma(i), gamma(i));
      ASSERT_LE(C.value(x_star + d), 1e-12) << "trial " << trial << " sample " << s;
    }
  }
  EXPECT_GT(robust_cases, 50);  // the check actually ran on many cases
}

TEST(Tightening, HessianBoundTooSmallAdmitsAViolation) {
  // C(x) = -0.01 + 0.5 q |x|^2 at x* = 0: the gradient vanishes, so with
  // H_max = 0 the tightened value -0.01 looks robust, but the box corner
  // gamma (1, 1) gives -0.01 + q gamma^2 > 0.
  const double q = 2.0, g = 0.2;
  const Eigen::Vector2d gamma(g, g), zero = Eigen::Vector2d::Zero();
  EXPECT_LE(tightened_constraint(-0.01, zero, gamma, 0.0), 0.0);
  EXPECT_GT(-0.01 + 0.5 * q * gamma.squaredNorm(), 0.0);        // the violating corner
  EXPECT_GT(tightened_constraint(-0.01, zero, gamma, q), 0.0);  // the true bound catches it
}

TEST(Tightening, KeepOutHessianBoundAndInputChecks) {
  // Hessian of -|d| in (p_a, p_b) at |d| = 4: eigenvalues 0 and -2/|d|.
  EXPECT_DOUBLE_EQ(keep_out_hessian_bound(4.0), 0.5);
  EXPECT_THROW(keep_out_hessian_bound(0.0), std::invalid_argument);
  EXPECT_THROW(tightened_constraint(0.0, Eigen::Vector2d::Zero(), Eigen::Vector2d(-1, 0), 1.0),
               std::invalid_argument);
  EXPECT_THROW(tightened_constraint(0.0, Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(), -1.0),
               std::invalid_argument);
}

}  // namespace
}  // namespace wolf
