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

// A model whose weighted Hessian is the central-difference reference (error
// O(step^2) where the models' own forward differences have O(step)): it
// isolates the RK4 chain through the stages from the stage Hessians' error.
class CentralHessianModel final : public DynamicsModel {
 public:
  explicit CentralHessianModel(const DynamicsModel& model) : model_(model) {}
  const VectorLayout& state_layout() const override { return model_.state_layout(); }
  const VectorLayout& control_layout() const override { return model_.control_layout(); }
  void dynamics(double t, const VecRef& x, const VecRef& u, VecOut xdot) const override {
    model_.dynamics(t, x, u, xdot);
  }
  void jacobians(double t, const VecRef& x, const VecRef& u, MatOut A, MatOut B) const override {
    model_.jacobians(t, x, u, A, B);
  }
  void weighted_hessian(double t, const VecRef& x, const VecRef& u, const VecRef& a,
                        MatOut H) const override {
    H = model_weighted_hessian_reference(model_, t, x, u, a);
  }

 private:
  const DynamicsModel& model_;
};

}  // namespace wolf::test
