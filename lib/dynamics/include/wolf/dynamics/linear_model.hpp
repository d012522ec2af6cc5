#pragma once
// Linear time-invariant model xdot = A x + B u, the canonical test plant of
// LQ games. A double integrator in `dim` axes is the special case
// A = [0 I; 0 0], B = [0; I] with named blocks position_m, velocity_m_s and
// control accel_m_s2.
#include <Eigen/Core>

#include "wolf/dynamics/model.hpp"

namespace wolf {

class LinearModel final : public DynamicsModel {
 public:
  // Generic layout: state "x" (n), control "u" (m). Throws on inconsistent sizes.
  LinearModel(Eigen::MatrixXd A, Eigen::MatrixXd B);
  LinearModel(Eigen::MatrixXd A, Eigen::MatrixXd B, VectorLayout state_layout,
              VectorLayout control_layout);

  const VectorLayout& state_layout() const override { return state_layout_; }
  const VectorLayout& control_layout() const override { return control_layout_; }
  void dynamics(double t, const VecRef& x, const VecRef& u, VecOut xdot) const override;
  void jacobians(double t, const VecRef& x, const VecRef& u, MatOut A, MatOut B) const override;
  void weighted_hessian(double, const VecRef&, const VecRef&, const VecRef&,
                        MatOut H) const override {
    H.setZero();
  }

  const Eigen::MatrixXd& A() const { return A_; }
  const Eigen::MatrixXd& B() const { return B_; }

 private:
  Eigen::MatrixXd A_;
  Eigen::MatrixXd B_;
  VectorLayout state_layout_;
  VectorLayout control_layout_;
};

// Double integrator in `dim` (1..3) axes.
LinearModel make_double_integrator(int dim);
VectorLayout double_integrator_state_layout(int dim);
VectorLayout double_integrator_control_layout(int dim);

}  // namespace wolf
