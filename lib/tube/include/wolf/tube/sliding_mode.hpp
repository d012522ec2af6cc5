#pragma once
// Sliding-mode ancillary controller of dynamic tube MPC (the paper, after
// Lopez, Slotine & How 2019), for agents whose state holds position and
// velocity pairs (p_j, v_j = p_j') with a control-affine, invertible
// acceleration a = a0(t, x) + B_a u.
//
// Per pair: s_j = v~_j + lambda p~_j, the error from the nominal x*(t). The
// law applied on the true state is
//   u = u* + B_a^-1 [ -(a0(x) - a0(x*)) - lambda v~ - (alpha Phi) sat(s / Phi) ],
// so that inside the boundary layer s' = d - alpha s for a disturbance d in
// the span of B_a: with the tube Phi' = -alpha Phi + D + eta the layer
// |s_j| <= Phi_j is invariant for |d_j| <= D (no model error, Delta = 0).
#include <functional>
#include <vector>

#include "wolf/dynamics/model.hpp"
#include "wolf/sim/control_law.hpp"

namespace wolf {

struct SlidingReference {
  std::function<void(double t, VecOut x_star)> state;    // nominal state x*(t)
  std::function<void(double t, VecOut u_star)> control;  // nominal control u*(t)
  std::function<void(double t, VecOut phi)> tube;        // Phi_j(t) > 0 per pair
  std::function<double(double t)> alpha;                 // cutoff frequency alpha(t) > 0
};

class SlidingModeController final : public ControlLaw {
 public:
  // position_offset / velocity_offset: the pairs' blocks in the state; the
  // acceleration's control matrix must be square (dim x m) and invertible.
  SlidingModeController(const DynamicsModel& model, int position_offset, int velocity_offset,
                        int dim, double lambda, SlidingReference reference);

  int control_dim() const override { return model_.control_dim(); }
  void control(double t, const VecRef& x, VecOut u) const override;

  // s(t, x) for the pairs.
  Eigen::VectorXd sliding_variable(double t, const VecRef& x) const;

 private:
  void acceleration_free(double t, const VecRef& x, VecOut a) const;  // a0 = a(x, u = 0)

  const DynamicsModel& model_;
  int p_, v_, dim_;
  double lambda_;
  SlidingReference ref_;
  Eigen::MatrixXd B_a_inv_;  // from the model's Jacobian at u = 0 (constant for control-affine)
  mutable Eigen::VectorXd x_star_, u_star_, phi_, xdot_, zero_u_;
};

}  // namespace wolf
