#pragma once
// Modified Rodrigues parameters (Schaub & Junkins, Analytical Mechanics of
// Space Systems, ch. 3) and the rotation helpers built on them.
#include <Eigen/Core>

namespace wolf::mrp {

// Skew-symmetric cross-product matrix: skew(a) * b = a x b.
Eigen::Matrix3d skew(const Eigen::Vector3d& a);

// Direction cosine matrix [BN] mapping N-frame components to B-frame:
// [BN] = I + (8 [s x]^2 - 4 (1 - s's) [s x]) / (1 + s's)^2.
Eigen::Matrix3d dcm_BN(const Eigen::Vector3d& sigma_BN);

// Kinematic matrix of the paper: sigma_dot = 1/4 B(sigma) omega,
// B = (1 - s's) I + 2 [s x] + 2 s s'.
Eigen::Matrix3d kinematics_matrix(const Eigen::Vector3d& sigma);

// The shadow set -sigma / |sigma|^2 describes the same attitude.
Eigen::Vector3d shadow(const Eigen::Vector3d& sigma);

// MRP of a rotation by `angle_rad` about the unit axis `axis`: axis tan(angle/4).
Eigen::Vector3d from_axis_angle(const Eigen::Vector3d& axis, double angle_rad);

}  // namespace wolf::mrp
