#include "wolf/dynamics/relative_orbit_model.hpp"

#include <cmath>
#include <stdexcept>

namespace wolf {

RelativeOrbitModel::RelativeOrbitModel(ChiefOrbit chief, double mass_kg)
    : chief_(std::move(chief)),
      mass_kg_(mass_kg),
      state_layout_(state_layout_spec()),
      control_layout_(control_layout_spec()) {
  if (!(mass_kg > 0.0)) throw std::invalid_argument("mass must be positive");
}

VectorLayout RelativeOrbitModel::state_layout_spec() {
  return VectorLayout({{"r_DC_H_m", 3, "m"}, {"v_DC_H_m_s", 3, "m/s"}});
}

VectorLayout RelativeOrbitModel::control_layout_spec() {
  return VectorLayout({{"thrust_H_N", 3, "N"}});
}

void RelativeOrbitModel::dynamics(double t, const VecRef& x, const VecRef& u, VecOut xdot) const {
  const ChiefState c = chief_.at(t);
  const double mu = chief_.elements().mu_m3_s2;
  const double w = c.theta_dot_rad_s, wd = c.theta_ddot_rad_s2;
  const Eigen::Vector3d r = x.segment<3>(0);
  const Eigen::Vector3d v = x.segment<3>(3);
  const Eigen::Vector3d r_DN(c.radius_m + r.x(), r.y(), r.z());
  const double rd = r_DN.norm();
  const Eigen::Vector3d gravity =
      -mu / (rd * rd * rd) * r_DN + Eigen::Vector3d(mu / (c.radius_m * c.radius_m), 0.0, 0.0);
  const Eigen::Vector3d frame(2.0 * w * v.y() + wd * r.y() + w * w * r.x(),
                              -2.0 * w * v.x() - wd * r.x() + w * w * r.y(), 0.0);
  xdot.segment<3>(0) = v;
  xdot.segment<3>(3) = gravity + frame + u.segment<3>(0) / mass_kg_;
}

void RelativeOrbitModel::jacobians(double t, const VecRef& x, const VecRef& /*u*/, MatOut A,
                                   MatOut B) const {
  const ChiefState c = chief_.at(t);
  const double mu = chief_.elements().mu_m3_s2;
  const double w = c.theta_dot_rad_s, wd = c.theta_ddot_rad_s2;
  const Eigen::Vector3d r_DN(c.radius_m + x(0), x(1), x(2));
  const double rd = r_DN.norm();
  const double rd3 = rd * rd * rd;

  A.setZero();
  A.block<3, 3>(0, 3).setIdentity();
  // Gravity gradient: d/dr of -mu R / |R|^3.
  A.block<3, 3>(3, 0) =
      -mu / rd3 * (Eigen::Matrix3d::Identity() - 3.0 * r_DN * r_DN.transpose() / (rd * rd));
  A(3, 0) += w * w;
  A(3, 1) += wd;
  A(4, 0) -= wd;
  A(4, 1) += w * w;
  A(3, 4) = 2.0 * w;
  A(4, 3) = -2.0 * w;

  B.setZero();
  B.block<3, 3>(3, 0) = Eigen::Matrix3d::Identity() / mass_kg_;
}

}  // namespace wolf
