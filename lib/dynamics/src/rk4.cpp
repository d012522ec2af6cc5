#include "wolf/dynamics/rk4.hpp"

namespace wolf {

Rk4Discretization::Rk4Discretization(const DynamicsModel& model) : model_(model) {
  const int n = model.state_dim(), m = model.control_dim();
  for (int s = 0; s < 4; ++s) {
    k_[s].resize(n);
    kx_[s].resize(n, n);
    ku_[s].resize(n, m);
  }
  for (int s = 0; s < 4; ++s) {
    A_stages_[s].resize(n, n);
    B_stages_[s].resize(n, m);
  }
  adjoint_.resize(n);
  stage_adjoint_.resize(n);
  stage_x_.resize(n);
  x_.resize(n);
  stage_hessian_.resize(n + m, n + m);
  stage_jacobian_.resize(n + m, n + m);
  pulled_.resize(n + m, n + m);
}

void Rk4Discretization::step(double t, double h, const VecRef& x, const VecRef& u, VecOut x_next) {
  x_ = x;
  h_ = h;
  for (int s = 0; s < 4; ++s) {
    stage_x_ = x;
    if (s > 0) stage_x_.noalias() += kStageTime[s] * h * k_[s - 1];
    model_.dynamics(t + kStageTime[s] * h, stage_x_, u, k_[s]);
  }
  x_next = x + h / 6.0 * (k_[0] + 2.0 * k_[1] + 2.0 * k_[2] + k_[3]);
}

// The four stages k_s = f(X_s, u) and their sensitivities kx_s, ku_s to
// (x, u), chained through the stage argument X_s = x + c_s h k_{s-1}; the
// stage Jacobians are kept for an adjoint pass.
void Rk4Discretization::stages_with_sensitivities(double t, double h, const VecRef& x,
                                                  const VecRef& u) {
  x_ = x;
  h_ = h;
  for (int s = 0; s < 4; ++s) {
    const double c = kStageTime[s];
    stage_x_ = x;
    if (s > 0) stage_x_.noalias() += c * h * k_[s - 1];
    model_.dynamics(t + c * h, stage_x_, u, k_[s]);
    model_.jacobians(t + c * h, stage_x_, u, A_stages_[s], B_stages_[s]);
    kx_[s] = A_stages_[s];
    ku_[s] = B_stages_[s];
    if (s > 0) {
      kx_[s].noalias() += c * h * A_stages_[s] * kx_[s - 1];
      ku_[s].noalias() += c * h * A_stages_[s] * ku_[s - 1];
    }
  }
}

void Rk4Discretization::step_with_jacobians(double t, double h, const VecRef& x, const VecRef& u,
                                            VecOut x_next, MatOut A_d, MatOut B_d) {
  stages_with_sensitivities(t, h, x, u);
  x_next = x + h / 6.0 * (k_[0] + 2.0 * k_[1] + 2.0 * k_[2] + k_[3]);
  A_d.setIdentity();
  A_d += h / 6.0 * (kx_[0] + 2.0 * kx_[1] + 2.0 * kx_[2] + kx_[3]);
  B_d = h / 6.0 * (ku_[0] + 2.0 * ku_[1] + 2.0 * ku_[2] + ku_[3]);
}

// F = x + sum_s w_s k_s, k_s = f(X_s, u), X_s = x + c_s h k_{s-1} (w = h b).
// The adjoint of k_s is a_s = w_s nu + c_{s+1} h A_{s+1}' a_{s+1} (the last
// term absent for s = 3). Every operation but the four f is linear in its
// arguments, so the Hessian of nu' F is the sum over the stages of a_s' f's
// Hessian at (X_s, u) pulled back by d(X_s, u) / d(x, u) = J_s.
void Rk4Discretization::weighted_hessian(double t, double h, const VecRef& x, const VecRef& u,
                                         const VecRef& nu, MatOut H) {
  const int n = model_.state_dim(), m = model_.control_dim();
  stages_with_sensitivities(t, h, x, u);
  H.setZero();
  for (int s = 3; s >= 0; --s) {
    const double c = kStageTime[s];
    adjoint_ = h * kStageWeight[s] * nu;
    if (s < 3) adjoint_.noalias() += kStageTime[s + 1] * h * stage_adjoint_;
    stage_adjoint_.noalias() = A_stages_[s].transpose() * adjoint_;
    stage_state(s, stage_x_);
    model_.weighted_hessian(t + c * h, stage_x_, u, adjoint_, stage_hessian_);
    if (s == 0) {  // X_0 = x: J_0 = I
      H += stage_hessian_;
      continue;
    }
    stage_jacobian_.setIdentity();
    stage_jacobian_.topLeftCorner(n, n).noalias() += c * h * kx_[s - 1];
    stage_jacobian_.topRightCorner(n, m) = c * h * ku_[s - 1];
    pulled_.noalias() = stage_hessian_ * stage_jacobian_;
    H.noalias() += stage_jacobian_.transpose() * pulled_;
  }
}

void Rk4Discretization::stage(int s, VecOut X_s, MatOut dX_dx, MatOut dX_du) const {
  if (s == 0) {
    X_s = x_;
    dX_dx.setIdentity();
    dX_du.setZero();
    return;
  }
  const double ch = kStageTime[s] * h_;
  X_s = x_ + ch * k_[s - 1];
  dX_dx.setIdentity();
  dX_dx += ch * kx_[s - 1];
  dX_du = ch * ku_[s - 1];
}

void Rk4Discretization::stage_state(int s, VecOut X_s) const {
  X_s = x_;
  if (s > 0) X_s.noalias() += kStageTime[s] * h_ * k_[s - 1];
}

}  // namespace wolf
