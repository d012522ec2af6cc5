#pragma once
// Zero-order-hold RK4 discretisation x_{k+1} = F(t_k, h, x_k, u_k) and its
// exact sensitivities A_d = dF/dx_k, B_d = dF/du_k, obtained by
// differentiating the same four stages (stage Jacobians evaluated at the
// stage times t, t + h/2, t + h/2, t + h). Using the Jacobian of the map that
// is actually applied leaves no infeasibility floor in sequential
// convexification.
#include <Eigen/Core>

#include "wolf/dynamics/model.hpp"

namespace wolf {

class Rk4Discretization {
 public:
  // Preallocates the workspace for `model`; one instance per thread.
  explicit Rk4Discretization(const DynamicsModel& model);

  void step(double t, double h, const VecRef& x, const VecRef& u, VecOut x_next);
  void step_with_jacobians(double t, double h, const VecRef& x, const VecRef& u, VecOut x_next,
                           MatOut A_d, MatOut B_d);
  // H ((n+m) x (n+m), assigned, not symmetrised): the Hessian in (x, u) of
  // nu' F(t, h, x, u), from the model's weighted Hessians at the four stages
  // (DynamicsModel::weighted_hessian) chained through the stages' sensitivities.
  void weighted_hessian(double t, double h, const VecRef& x, const VecRef& u, const VecRef& nu,
                        MatOut H);

  // After step_with_jacobians (and before the next step): stage s (0..3) state X_s = x + c_s h
  // k_{s-1}, its time t + c_s h, and its sensitivities to x and u. Quadratures over the interval
  // (continuous-time constraint accumulators) use the weights b = (1, 2, 2, 1) / 6 at these stages.
  static constexpr double kStageTime[4] = {0.0, 0.5, 0.5, 1.0};
  static constexpr double kStageWeight[4] = {1.0 / 6.0, 2.0 / 6.0, 2.0 / 6.0, 1.0 / 6.0};
  void stage(int s, VecOut X_s, MatOut dX_dx, MatOut dX_du) const;
  // Stage s's state alone, after any of the three steps (a quadrature's value
  // without its derivatives).
  void stage_state(int s, VecOut X_s) const;

 private:
  const DynamicsModel& model_;
  Eigen::VectorXd x_;
  double h_ = 0.0;
  Eigen::VectorXd k_[4];
  Eigen::VectorXd stage_x_;
  Eigen::MatrixXd kx_[4], ku_[4];
  Eigen::MatrixXd A_stages_[4], B_stages_[4];  // stage Jacobians
  Eigen::VectorXd adjoint_, stage_adjoint_;    // a_s and A_s' a_s
  Eigen::MatrixXd stage_hessian_, stage_jacobian_, pulled_;

  void stages_with_sensitivities(double t, double h, const VecRef& x, const VecRef& u);
};

}  // namespace wolf
