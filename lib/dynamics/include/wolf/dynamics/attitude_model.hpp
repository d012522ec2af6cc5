#pragma once
// Rigid-body attitude with MRPs (the paper's Preliminaries):
//   sigma_BN' = 1/4 B(sigma) omega_BN_B
//   J omega_BN_B' = -omega x J omega + tau_B   (reaction-wheel torque)
// State [sigma_BN (3), omega_BN_B_rad_s (3)], control [torque_B_N_m (3)].
// Truth propagation switches to the shadow set when |sigma| crosses 1.
#include <Eigen/Core>

#include "wolf/dynamics/model.hpp"

namespace wolf {

class AttitudeModel final : public DynamicsModel {
 public:
  // Throws std::invalid_argument unless the inertia is symmetric positive definite.
  explicit AttitudeModel(const Eigen::Matrix3d& inertia_kg_m2);
  static VectorLayout state_layout_spec();
  static VectorLayout control_layout_spec();

  const VectorLayout& state_layout() const override { return state_layout_; }
  const VectorLayout& control_layout() const override { return control_layout_; }
  void dynamics(double t, const VecRef& x, const VecRef& u, VecOut xdot) const override;
  void jacobians(double t, const VecRef& x, const VecRef& u, MatOut A, MatOut B) const override;

  int event_count() const override { return 1; }
  void event_functions(const VecRef& x, VecOut g) const override;
  void apply_event(int index, VecOut x) const override;

  const Eigen::Matrix3d& inertia_kg_m2() const { return inertia_; }

 private:
  Eigen::Matrix3d inertia_;
  Eigen::Matrix3d inertia_inv_;
  VectorLayout state_layout_;
  VectorLayout control_layout_;
};

}  // namespace wolf
