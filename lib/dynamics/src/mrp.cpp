#include "wolf/dynamics/mrp.hpp"

#include <Eigen/Geometry>
#include <cmath>

namespace wolf::mrp {

Eigen::Matrix3d skew(const Eigen::Vector3d& a) {
  Eigen::Matrix3d S;
  S << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
  return S;
}

Eigen::Matrix3d dcm_BN(const Eigen::Vector3d& sigma_BN) {
  const double s2 = sigma_BN.squaredNorm();
  const Eigen::Matrix3d S = skew(sigma_BN);
  const double denom = (1.0 + s2) * (1.0 + s2);
  return Eigen::Matrix3d::Identity() + (8.0 * S * S - 4.0 * (1.0 - s2) * S) / denom;
}

Eigen::Matrix3d kinematics_matrix(const Eigen::Vector3d& sigma) {
  return (1.0 - sigma.squaredNorm()) * Eigen::Matrix3d::Identity() + 2.0 * skew(sigma) +
         2.0 * sigma * sigma.transpose();
}

Eigen::Vector3d shadow(const Eigen::Vector3d& sigma) {
  return -sigma / sigma.squaredNorm();
}

Eigen::Vector3d from_axis_angle(const Eigen::Vector3d& axis, double angle_rad) {
  return axis.normalized() * std::tan(angle_rad / 4.0);
}

}  // namespace wolf::mrp
