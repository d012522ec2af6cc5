#pragma once
// Modified Rodrigues parameters (Schaub & Junkins, Analytical Mechanics of
// Space Systems, ch. 3) and the rotation helpers built on them.
#include <Eigen/Core>

namespace wolf::mrp {

// Skew-symmetric cross-product matrix: skew(a) * b = a x b. Templated on the
// scalar so automatic differentiation can run through it.
template <class T>
Eigen::Matrix<T, 3, 3> skew(const Eigen::Matrix<T, 3, 1>& a) {
  Eigen::Matrix<T, 3, 3> S;
  S << T(0.0), -a.z(), a.y(), a.z(), T(0.0), -a.x(), -a.y(), a.x(), T(0.0);
  return S;
}

// Direction cosine matrix [BN] mapping N-frame components to B-frame:
// [BN] = I + (8 [s x]^2 - 4 (1 - s's) [s x]) / (1 + s's)^2.
template <class T>
Eigen::Matrix<T, 3, 3> dcm_BN(const Eigen::Matrix<T, 3, 1>& sigma_BN) {
  const T s2 = sigma_BN.squaredNorm();
  const Eigen::Matrix<T, 3, 3> S = skew(sigma_BN);
  const T denom = (1.0 + s2) * (1.0 + s2);
  Eigen::Matrix<T, 3, 3> C = (8.0 * S * S - 4.0 * (1.0 - s2) * S) / denom;
  C.diagonal().array() += T(1.0);
  return C;
}

// Double versions, so that Eigen expressions convert implicitly.
inline Eigen::Matrix3d skew(const Eigen::Vector3d& a) {
  return skew<double>(a);
}
inline Eigen::Matrix3d dcm_BN(const Eigen::Vector3d& sigma_BN) {
  return dcm_BN<double>(sigma_BN);
}

// Kinematic matrix of the paper: sigma_dot = 1/4 B(sigma) omega,
// B = (1 - s's) I + 2 [s x] + 2 s s'.
Eigen::Matrix3d kinematics_matrix(const Eigen::Vector3d& sigma);

// The shadow set -sigma / |sigma|^2 describes the same attitude.
Eigen::Vector3d shadow(const Eigen::Vector3d& sigma);

// MRP of a rotation by `angle_rad` about the unit axis `axis`: axis tan(angle/4).
Eigen::Vector3d from_axis_angle(const Eigen::Vector3d& axis, double angle_rad);

}  // namespace wolf::mrp
