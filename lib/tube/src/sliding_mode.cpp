#include "wolf/tube/sliding_mode.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <stdexcept>

namespace wolf {

SlidingModeController::SlidingModeController(const DynamicsModel& model, SlidingPairs pairs,
                                             const TubeReference& reference)
    : model_(model), pairs_(std::move(pairs)), reference_(reference) {
  const int n = model.state_dim(), m = model.control_dim(), q = pairs_.size();
  if (q != m || static_cast<int>(pairs_.velocity.size()) != q || pairs_.lambda.size() != q)
    throw std::invalid_argument("sliding control needs one pair per control");
  if (!(pairs_.lambda.array() > 0.0).all()) throw std::invalid_argument("lambda must be positive");
  x_star_.resize(n);
  u_star_.resize(m);
  phi_.resize(q);
  xdot_.resize(n);
  zero_u_ = Eigen::VectorXd::Zero(m);
  Eigen::MatrixXd A(n, n), B(n, m);
  model.jacobians(0.0, Eigen::VectorXd::Zero(n), zero_u_, A, B);
  Eigen::MatrixXd B_a(q, m);
  for (int j = 0; j < q; ++j) B_a.row(j) = B.row(pairs_.velocity[j]);
  Eigen::FullPivLU<Eigen::MatrixXd> lu(B_a);
  if (!lu.isInvertible()) throw std::invalid_argument("acceleration control matrix is singular");
  B_a_inv_ = lu.inverse();
}

void SlidingModeController::free_rates(double t, const VecRef& x, Eigen::VectorXd& p_rate,
                                       Eigen::VectorXd& a0) const {
  model_.dynamics(t, x, zero_u_, xdot_);
  const int q = pairs_.size();
  p_rate.resize(q);
  a0.resize(q);
  for (int j = 0; j < q; ++j) {
    p_rate(j) = xdot_(pairs_.position[j]);
    a0(j) = xdot_(pairs_.velocity[j]);
  }
}

const Eigen::VectorXd& SlidingModeController::aligned(const VecRef& x) const {
  x_aligned_ = x;
  const int o = pairs_.mrp_offset;
  if (o < 0) return x_aligned_;
  const Eigen::Vector3d sigma = x.segment<3>(o), sigma_star = x_star_.segment<3>(o);
  const double s2 = sigma.squaredNorm();
  if (s2 == 0.0) return x_aligned_;
  const Eigen::Vector3d shadow = -sigma / s2;
  if ((shadow - sigma_star).norm() < (sigma - sigma_star).norm()) x_aligned_.segment<3>(o) = shadow;
  return x_aligned_;
}

Eigen::VectorXd SlidingModeController::sliding_error(const VecRef& x) const {
  Eigen::VectorXd s(pairs_.size());
  for (int j = 0; j < pairs_.size(); ++j) {
    const int p = pairs_.position[j], v = pairs_.velocity[j];
    s(j) = (x(v) - x_star_(v)) + pairs_.lambda(j) * (x(p) - x_star_(p));
  }
  return s;
}

void SlidingModeController::sliding_state(double t, const VecRef& x, VecOut s, VecOut phi) const {
  reference_.sample(t, x_star_, u_star_, phi);
  s = sliding_error(aligned(x));
}

void SlidingModeController::tracking_error(double t, const VecRef& x, VecOut error,
                                           VecOut u_star) const {
  reference_.sample(t, x_star_, u_star, phi_);
  error = aligned(x) - x_star_;
}

void SlidingModeController::control(double t, const VecRef& x, VecOut u) const {
  const int q = pairs_.size();
  const double alpha = reference_.sample(t, x_star_, u_star_, phi_);
  const Eigen::VectorXd& xa = aligned(x);
  const Eigen::VectorXd s = sliding_error(xa);
  Eigen::VectorXd p_rate, a0, p_rate_star, a0_star;
  free_rates(t, xa, p_rate, a0);
  free_rates(t, x_star_, p_rate_star, a0_star);
  Eigen::VectorXd correction = -(a0 - a0_star) - pairs_.lambda.cwiseProduct(p_rate - p_rate_star);
  for (int j = 0; j < q; ++j)
    correction(j) -= alpha * phi_(j) * std::clamp(s(j) / phi_(j), -1.0, 1.0);
  u = u_star_ + B_a_inv_ * correction;
}

}  // namespace wolf
