#include "wolf/dynamics/rk4.hpp"

namespace wolf {

Rk4Discretization::Rk4Discretization(const DynamicsModel& model) : model_(model) {
  const int n = model.state_dim(), m = model.control_dim();
  for (int s = 0; s < 4; ++s) {
    k_[s].resize(n);
    kx_[s].resize(n, n);
    ku_[s].resize(n, m);
  }
  stage_x_.resize(n);
  x_.resize(n);
  A_stage_.resize(n, n);
  B_stage_.resize(n, m);
}

void Rk4Discretization::step(double t, double h, const VecRef& x, const VecRef& u, VecOut x_next) {
  for (int s = 0; s < 4; ++s) {
    stage_x_ = x;
    if (s > 0) stage_x_.noalias() += kStageTime[s] * h * k_[s - 1];
    model_.dynamics(t + kStageTime[s] * h, stage_x_, u, k_[s]);
  }
  x_next = x + h / 6.0 * (k_[0] + 2.0 * k_[1] + 2.0 * k_[2] + k_[3]);
}

void Rk4Discretization::step_with_jacobians(double t, double h, const VecRef& x, const VecRef& u,
                                            VecOut x_next, MatOut A_d, MatOut B_d) {
  x_ = x;
  h_ = h;
  for (int s = 0; s < 4; ++s) {
    const double c = kStageTime[s];
    stage_x_ = x;
    if (s > 0) stage_x_.noalias() += c * h * k_[s - 1];
    model_.dynamics(t + c * h, stage_x_, u, k_[s]);
    model_.jacobians(t + c * h, stage_x_, u, A_stage_, B_stage_);
    // Chain rule through the stage argument x + c h k_{s-1}(x, u).
    if (s == 0) {
      kx_[s] = A_stage_;
      ku_[s] = B_stage_;
    } else {
      kx_[s] = A_stage_;
      kx_[s].noalias() += c * h * A_stage_ * kx_[s - 1];
      ku_[s] = B_stage_;
      ku_[s].noalias() += c * h * A_stage_ * ku_[s - 1];
    }
  }
  x_next = x + h / 6.0 * (k_[0] + 2.0 * k_[1] + 2.0 * k_[2] + k_[3]);
  A_d.setIdentity();
  A_d += h / 6.0 * (kx_[0] + 2.0 * kx_[1] + 2.0 * kx_[2] + kx_[3]);
  B_d = h / 6.0 * (ku_[0] + 2.0 * ku_[1] + 2.0 * ku_[2] + ku_[3]);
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

}  // namespace wolf
