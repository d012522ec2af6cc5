#pragma once
// The nominal a WOLF agent's sliding controller tracks: its plan (initial
// knot X_0 of the tube model's state, zero-order-hold controls U) rolled out
// by the planning model's RK4 map (the solver's discretisation; equal to the
// plan's knots up to its dynamics defects) and evaluated between the knots by
// one RK4 step from the last one, so x*(t), Phi(t) and alpha(t) are
// continuous and x*' = f(x*, u*) holds to RK4 accuracy.
#include <vector>

#include "wolf/dynamics/rk4.hpp"
#include "wolf/tube/sliding_mode.hpp"
#include "wolf/tube/tube_model.hpp"

namespace wolf {

class PlanTubeReference final : public TubeReference {
 public:
  PlanTubeReference(const TubeModel& model, Eigen::MatrixXd X, Eigen::MatrixXd U, double t0_s,
                    double dt_s);
  double sample(double t, VecOut x_star, VecOut u_star, VecOut phi) const override;
  // The tube state z(t) = [Phi; P; Gamma; alpha] of the nominal at t.
  Eigen::VectorXd tube_state(double t) const;
  std::vector<double> breakpoints() const override;

 private:
  const TubeModel& model_;
  Eigen::MatrixXd X_, U_;
  double t0_s_, dt_s_;
  mutable Rk4Discretization rk4_;
  mutable Eigen::VectorXd x_;
  mutable double t_cached_;
  void advance_to(double t) const;  // x_ at t, one RK4 step from the knot before it
  int knot_before(double t) const;
};

}  // namespace wolf
