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

 private:
  const DynamicsModel& model_;
  Eigen::VectorXd k_[4];
  Eigen::VectorXd stage_x_;
  Eigen::MatrixXd A_stage_, B_stage_;
  Eigen::MatrixXd kx_[4], ku_[4];
};

}  // namespace wolf
