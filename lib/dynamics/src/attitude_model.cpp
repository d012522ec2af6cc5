#include "wolf/dynamics/attitude_model.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <stdexcept>

#include "wolf/dynamics/mrp.hpp"

namespace wolf {

AttitudeModel::AttitudeModel(const Eigen::Matrix3d& inertia_kg_m2)
    : inertia_(inertia_kg_m2),
      state_layout_(state_layout_spec()),
      control_layout_(control_layout_spec()) {
  if (!inertia_.isApprox(inertia_.transpose(), 1e-12))
    throw std::invalid_argument("inertia tensor must be symmetric");
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(inertia_);
  if (!(eig.eigenvalues().minCoeff() > 0.0))
    throw std::invalid_argument("inertia tensor must be positive definite");
  inertia_inv_ = inertia_.inverse();
}

VectorLayout AttitudeModel::state_layout_spec() {
  return VectorLayout({{"sigma_BN", 3, "1"}, {"omega_BN_B_rad_s", 3, "rad/s"}});
}

VectorLayout AttitudeModel::control_layout_spec() {
  return VectorLayout({{"torque_B_N_m", 3, "N m"}});
}

void AttitudeModel::dynamics(double /*t*/, const VecRef& x, const VecRef& u, VecOut xdot) const {
  const Eigen::Vector3d sigma = x.segment<3>(0);
  const Eigen::Vector3d omega = x.segment<3>(3);
  xdot.segment<3>(0) = 0.25 * mrp::kinematics_matrix(sigma) * omega;
  xdot.segment<3>(3) = inertia_inv_ * (-omega.cross(inertia_ * omega) + u.segment<3>(0));
}

void AttitudeModel::jacobians(double /*t*/, const VecRef& x, const VecRef& /*u*/, MatOut A,
                              MatOut B) const {
  const Eigen::Vector3d sigma = x.segment<3>(0);
  const Eigen::Vector3d omega = x.segment<3>(3);
  const Eigen::Matrix3d I3 = Eigen::Matrix3d::Identity();
  A.setZero();
  // d/dsigma of B(sigma) omega = -2 omega sigma' - 2 [omega x] + 2 (sigma'omega) I + 2 sigma
  // omega'.
  A.block<3, 3>(0, 0) = 0.25 * (-2.0 * omega * sigma.transpose() - 2.0 * mrp::skew(omega) +
                                2.0 * sigma.dot(omega) * I3 + 2.0 * sigma * omega.transpose());
  A.block<3, 3>(0, 3) = 0.25 * mrp::kinematics_matrix(sigma);
  A.block<3, 3>(3, 3) =
      inertia_inv_ * (-mrp::skew(omega) * inertia_ + mrp::skew(Eigen::Vector3d(inertia_ * omega)));
  B.setZero();
  B.block<3, 3>(3, 0) = inertia_inv_;
}

void AttitudeModel::event_functions(const VecRef& x, VecOut g) const {
  g(0) = x.segment<3>(0).squaredNorm() - 1.0;
}

void AttitudeModel::apply_event(int /*index*/, VecOut x) const {
  x.segment<3>(0) = mrp::shadow(x.segment<3>(0));
}

}  // namespace wolf
