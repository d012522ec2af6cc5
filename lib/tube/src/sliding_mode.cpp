#include "wolf/tube/sliding_mode.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <stdexcept>

namespace wolf {

SlidingModeController::SlidingModeController(const DynamicsModel& model, int position_offset,
                                             int velocity_offset, int dim, double lambda,
                                             SlidingReference reference)
    : model_(model),
      p_(position_offset),
      v_(velocity_offset),
      dim_(dim),
      lambda_(lambda),
      ref_(std::move(reference)) {
  const int n = model.state_dim(), m = model.control_dim();
  if (dim != m) throw std::invalid_argument("sliding control needs one control per pair");
  if (!(lambda > 0.0)) throw std::invalid_argument("lambda must be positive");
  x_star_.resize(n);
  u_star_.resize(m);
  phi_.resize(dim);
  xdot_.resize(n);
  zero_u_ = Eigen::VectorXd::Zero(m);
  Eigen::MatrixXd A(n, n), B(n, m);
  model.jacobians(0.0, Eigen::VectorXd::Zero(n), zero_u_, A, B);
  const Eigen::MatrixXd B_a = B.middleRows(v_, dim_);
  Eigen::FullPivLU<Eigen::MatrixXd> lu(B_a);
  if (!lu.isInvertible()) throw std::invalid_argument("acceleration control matrix is singular");
  B_a_inv_ = lu.inverse();
}

void SlidingModeController::acceleration_free(double t, const VecRef& x, VecOut a) const {
  model_.dynamics(t, x, zero_u_, xdot_);
  a = xdot_.segment(v_, dim_);
}

Eigen::VectorXd SlidingModeController::sliding_variable(double t, const VecRef& x) const {
  ref_.state(t, x_star_);
  return (x.segment(v_, dim_) - x_star_.segment(v_, dim_)) +
         lambda_ * (x.segment(p_, dim_) - x_star_.segment(p_, dim_));
}

void SlidingModeController::control(double t, const VecRef& x, VecOut u) const {
  ref_.state(t, x_star_);
  ref_.control(t, u_star_);
  ref_.tube(t, phi_);
  const double alpha = ref_.alpha(t);
  const Eigen::VectorXd v_err = x.segment(v_, dim_) - x_star_.segment(v_, dim_);
  const Eigen::VectorXd s = v_err + lambda_ * (x.segment(p_, dim_) - x_star_.segment(p_, dim_));
  Eigen::VectorXd a0(dim_), a0_star(dim_);
  acceleration_free(t, x, a0);
  acceleration_free(t, x_star_, a0_star);
  Eigen::VectorXd correction = -(a0 - a0_star) - lambda_ * v_err;
  for (int j = 0; j < dim_; ++j)
    correction(j) -= alpha * phi_(j) * std::clamp(s(j) / phi_(j), -1.0, 1.0);
  u = u_star_ + B_a_inv_ * correction;
}

}  // namespace wolf
