// MRP conventions and rigid-body attitude propagation: DCM against the
// axis-angle formula, kinematics against the DCM rate, torque-free
// conservation laws across shadow-set switches.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "wolf/dynamics/attitude_model.hpp"
#include "wolf/dynamics/mrp.hpp"
#include "wolf/sim/truth_simulator.hpp"

namespace wolf {
namespace {

// Frame rotation by `angle` about unit `e`: [BN] = cos I + (1 - cos) e e' - sin [e x].
Eigen::Matrix3d axis_angle_dcm(const Eigen::Vector3d& e, double angle) {
  return std::cos(angle) * Eigen::Matrix3d::Identity() +
         (1.0 - std::cos(angle)) * e * e.transpose() - std::sin(angle) * mrp::skew(e);
}

TEST(Mrp, DcmMatchesAxisAngleFormula) {
  const Eigen::Vector3d e = Eigen::Vector3d(1.0, -2.0, 0.5).normalized();
  for (double angle : {0.1, 1.0, 2.5, 3.0, 4.0, 6.0}) {
    const Eigen::Matrix3d C = mrp::dcm_BN(mrp::from_axis_angle(e, angle));
    EXPECT_LT((C - axis_angle_dcm(e, angle)).norm(), 1e-13) << angle;
    EXPECT_LT((C * C.transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-13);
    EXPECT_NEAR(C.determinant(), 1.0, 1e-13);
  }
}

TEST(Mrp, ShadowSetDescribesTheSameAttitude) {
  const Eigen::Vector3d sigma(0.7, -0.5, 0.4);
  EXPECT_LT((mrp::dcm_BN(sigma) - mrp::dcm_BN(mrp::shadow(sigma))).norm(), 1e-13);
  EXPECT_NEAR(mrp::shadow(sigma).norm(), 1.0 / sigma.norm(), 1e-14);
}

TEST(Mrp, KinematicsMatchDcmRate) {
  // d[BN]/dt = -[omega x] [BN] for omega = omega_BN in B components.
  const Eigen::Vector3d sigma(0.2, -0.3, 0.1), omega(0.05, 0.02, -0.04);
  const Eigen::Vector3d sigma_dot = 0.25 * mrp::kinematics_matrix(sigma) * omega;
  const double h = 1e-6;
  const Eigen::Matrix3d dC =
      (mrp::dcm_BN(sigma + h * sigma_dot) - mrp::dcm_BN(sigma - h * sigma_dot)) / (2 * h);
  EXPECT_LT((dC + mrp::skew(omega) * mrp::dcm_BN(sigma)).norm(), 1e-9);
}

TEST(Attitude, TorqueFreeMotionConservesEnergyAndInertialMomentumAcrossSwitches) {
  Eigen::Matrix3d J;
  J << 10.0, 0.4, -0.2, 0.4, 12.0, 0.3, -0.2, 0.3, 8.0;
  const AttitudeModel model(J);
  const PiecewiseConstantControl no_torque(3, {});
  Eigen::VectorXd x0(6);
  x0 << 0.1, -0.2, 0.3, 0.3, 0.1, -0.2;
  IntegratorSettings settings;
  settings.rtol = 1e-12;
  settings.atol = 1e-12;
  const TruthResult truth =
      simulate_truth({{&model, &no_torque, nullptr, x0}}, 0.0, 300.0, 0.5, settings);
  ASSERT_EQ(truth.status, SimStatus::kSuccess) << truth.message;
  EXPECT_GE(truth.events, 3);  // |sigma| crossed 1 several times

  auto energy = [&](const Eigen::Vector3d& w) { return 0.5 * w.dot(J * w); };
  // Angular momentum in N components, H_N = [BN]' J omega: constant, and it
  // jumps if a shadow-set switch changes the attitude.
  auto momentum_N = [&](const Eigen::VectorXd& x) {
    return Eigen::Vector3d(mrp::dcm_BN(x.head<3>()).transpose() * J * x.tail<3>());
  };
  const double T0 = energy(x0.tail<3>());
  const Eigen::Vector3d H0 = momentum_N(x0);
  for (Eigen::Index k = 0; k < truth.t_s.size(); ++k) {
    const Eigen::VectorXd x = truth.agents[0].x.row(k).transpose();
    EXPECT_LE(x.head<3>().norm(), 1.0 + 1e-9) << "t=" << truth.t_s(k);
    EXPECT_NEAR(energy(x.tail<3>()), T0, 1e-9 * T0);
    EXPECT_NEAR((J * x.tail<3>()).norm(), H0.norm(), 1e-9 * H0.norm());
    EXPECT_LT((momentum_N(x) - H0).norm(), 1e-8 * H0.norm()) << "t=" << truth.t_s(k);
  }
}

TEST(Attitude, RejectsNonPhysicalInertia) {
  Eigen::Matrix3d J = Eigen::Matrix3d::Identity();
  J(0, 0) = -1.0;
  EXPECT_THROW(AttitudeModel{J}, std::invalid_argument);
  J = Eigen::Matrix3d::Identity();
  J(0, 1) = 0.5;
  EXPECT_THROW(AttitudeModel{J}, std::invalid_argument);
}

}  // namespace
}  // namespace wolf
