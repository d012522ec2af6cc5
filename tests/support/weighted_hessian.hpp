#pragma once
// References for weighted Hessians of dynamics: central differences of the
// exact weighted Jacobians, of a model (a' f) and of its RK4 step (nu' F).
#include <Eigen/Core>

#include "finite_difference.hpp"
#include "wolf/dynamics/model.hpp"
#include "wolf/dynamics/rk4.hpp"

namespace wolf::test {

// The derivatives' scale: a reference's largest entry (at least 1).
inline double derivative_scale(const Eigen::MatrixXd& reference) {
  return std::max(1.0, reference.cwiseAbs().maxCoeff());
}

// d/d(x, u) of [A' a; B' a] at (x, u), central differences.
inline Eigen::MatrixXd model_weighted_hessian_reference(const DynamicsModel& model, double t,
                                                        const Eigen::VectorXd& x,
                                                        const Eigen::VectorXd& u,
                                                        const Eigen::VectorXd& a) {
  const int n = model.state_dim(), m = model.control_dim();
  Eigen::VectorXd w(n + m);
  w << x, u;
  return central_difference(
      [&](const Eigen::VectorXd& v) {
        Eigen::MatrixXd A(n, n), B(n, m);
        model.jacobians(t, v.head(n), v.tail(m), A, B);
        Eigen::VectorXd g(n + m);
        g << A.transpose() * a, B.transpose() * a;
        return g;
      },
      w);
}

// d/d(x, u) of [A_d' nu; B_d' nu] of the RK4 step, fourth-order differences
// with relative step `rel_step`.
inline Eigen::MatrixXd rk4_weighted_hessian_reference(const DynamicsModel& model, double t,
                                                      double h, const Eigen::VectorXd& x,
                                                      const Eigen::VectorXd& u,
                                                      const Eigen::VectorXd& nu, double rel_step) {
  const int n = model.state_dim(), m = model.control_dim();
  Rk4Discretization rk4(model);
  Eigen::VectorXd w(n + m);
  w << x, u;
  return central_difference4(
      [&](const Eigen::VectorXd& v) {
        Eigen::VectorXd next(n);
        Eigen::MatrixXd Ad(n, n), Bd(n, m);
        rk4.step_with_jacobians(t, h, v.head(n), v.tail(m), next, Ad, Bd);
        Eigen::VectorXd g(n + m);
        g << Ad.transpose() * nu, Bd.transpose() * nu;
        return g;
      },
      w, rel_step);
}

}  // namespace wolf::test
