#include "wolf/dynamics/mrp.hpp"

#include <Eigen/Geometry>
#include <cmath>

namespace wolf::mrp {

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
