#pragma once
// Sliding-mode ancillary controller of dynamic tube MPC (the paper's
// "Dynamic Tube Model Predictive Control", after Lopez, Slotine & How 2019),
// evaluated on the true state inside the truth simulation.
//
// Per sliding pair j (tube_model.hpp) s_j = v~_j + lambda_j p~_j, the error
// from the nominal x*(t). With the pair rates p' = P(x) and the free
// accelerations v' = a0(x) + B_a u (control-affine, B_a square, invertible
// and constant), the law
//   u = u* + B_a^-1 [ -(a0(x) - a0(x*)) - lambda o (P(x) - P(x*))
//                     - alpha Phi o sat(s / Phi) ]
// gives s' = B_a d - alpha Phi o sat(s / Phi) for a disturbance d added to
// the control: inside the layer s' = B_a d - alpha s, and on its boundary
// s' <= D - alpha Phi < Phi' (Phi' = -alpha Phi + D + eta, eta > 0), so the
// layer |s_j| <= Phi_j is invariant (no model error).
#include <vector>

#include "wolf/dynamics/model.hpp"
#include "wolf/sim/control_law.hpp"
#include "wolf/tube/tube_model.hpp"

namespace wolf {

// The nominal the controller tracks: state, control and tube at time t.
class TubeReference {
 public:
  virtual ~TubeReference() = default;
  // x_star (n), u_star (m), phi (pairs) assigned; returns alpha(t) > 0.
  virtual double sample(double t, VecOut x_star, VecOut u_star, VecOut phi) const = 0;
  // Times where u* jumps (the plan's knots).
  virtual std::vector<double> breakpoints() const { return {}; }
};

class SlidingModeController final : public ControlLaw {
 public:
  // Throws std::invalid_argument unless there is one pair per control and
  // B_a (the velocity rows of df/du) is invertible.
  SlidingModeController(const DynamicsModel& model, SlidingPairs pairs,
                        const TubeReference& reference);

  int control_dim() const override { return model_.control_dim(); }
  void control(double t, const VecRef& x, VecOut u) const override;
  std::vector<double> breakpoints() const override { return reference_.breakpoints(); }

  // s(t, x) and Phi(t) for the pairs (the tube's utilisation is |s| / Phi).
  void sliding_state(double t, const VecRef& x, VecOut s, VecOut phi) const;
  // The error x - x*(t), its MRP (if any) taken in the set nearer the
  // nominal's, and the nominal control u*(t).
  void tracking_error(double t, const VecRef& x, VecOut error, VecOut u_star) const;

 private:
  Eigen::VectorXd sliding_error(const VecRef& x) const;  // s against x_star_
  // x with its MRP (if any) in the set nearer x_star_'s.
  const Eigen::VectorXd& aligned(const VecRef& x) const;
  // Pair rates P and free accelerations a0 = v'(x, u = 0).
  void free_rates(double t, const VecRef& x, Eigen::VectorXd& p_rate, Eigen::VectorXd& a0) const;

  const DynamicsModel& model_;
  SlidingPairs pairs_;
  const TubeReference& reference_;
  Eigen::MatrixXd B_a_inv_;
  mutable Eigen::VectorXd x_star_, u_star_, phi_, xdot_, zero_u_, x_aligned_;
};

}  // namespace wolf
