#pragma once
// Nonlinear relative translational motion of a deputy D about a Keplerian
// chief C, in the rotating Hill frame H (Schaub & Junkins eq. 14.17):
//
//   x'' = 2 th' y' + th'' y + th'^2 x - mu (r_C + x) / r_D^3 + mu / r_C^2 + a_x
//   y'' = -2 th' x' - th'' x + th'^2 y - mu y / r_D^3 + a_y
//   z'' = -mu z / r_D^3 + a_z
//
// with r_D = |(r_C + x, y, z)|, th'' = -2 r_C' th' / r_C, and the control
// acceleration a = F_H / m (thrust expressed in the Hill frame).
// State [r_DC_H_m (3), v_DC_H_m_s (3)], control [thrust_H_N (3)].
#include <Eigen/Core>

#include "wolf/dynamics/chief_orbit.hpp"
#include "wolf/dynamics/model.hpp"

namespace wolf {

class RelativeOrbitModel final : public DynamicsModel {
 public:
  RelativeOrbitModel(ChiefOrbit chief, double mass_kg);
  static VectorLayout state_layout_spec();
  static VectorLayout control_layout_spec();

  const VectorLayout& state_layout() const override { return state_layout_; }
  const VectorLayout& control_layout() const override { return control_layout_; }
  void dynamics(double t, const VecRef& x, const VecRef& u, VecOut xdot) const override;
  void jacobians(double t, const VecRef& x, const VecRef& u, MatOut A, MatOut B) const override;

  const ChiefOrbit& chief() const { return chief_; }
  double mass_kg() const { return mass_kg_; }

 private:
  ChiefOrbit chief_;
  double mass_kg_;
  VectorLayout state_layout_;
  VectorLayout control_layout_;
};

}  // namespace wolf
