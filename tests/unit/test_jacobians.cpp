// Every model Jacobian and every RK4 discretisation Jacobian against central
// differences (step 1e-6 max(1, |x_i|)), including the time-varying
// relative-orbit model on an elliptic chief.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>

#include "../support/finite_difference.hpp"
#include "../support/weighted_hessian.hpp"
#include "wolf/dynamics/attitude_model.hpp"
#include "wolf/dynamics/augmented_model.hpp"
#include "wolf/dynamics/linear_model.hpp"
#include "wolf/dynamics/relative_orbit_model.hpp"
#include "wolf/dynamics/rk4.hpp"
#include "wolf/dynamics/spacecraft_model.hpp"

namespace wolf {
namespace {

struct Case {
  std::string name;
  std::shared_ptr<DynamicsModel> model;
  Eigen::VectorXd x, u;
  double t;
};

ChiefOrbit elliptic_chief() {
  KeplerElements el;
  el.semi_major_axis_m = 7000e3;
  el.eccentricity = 0.1;
  el.inclination_rad = 0.9;
  el.true_anomaly_rad = 1.1;
  return ChiefOrbit(el);
}

Eigen::Matrix3d inertia() {
  Eigen::Matrix3d J;
  J << 10.0, 0.4, -0.2, 0.4, 12.0, 0.3, -0.2, 0.3, 8.0;
  return J;
}

std::vector<Case> cases() {
  std::vector<Case> c;
  Eigen::VectorXd x6(6), u3(3), x12(12), u6(6);
  x6 << 150.0, -320.0, 45.0, 0.12, -0.3, 0.05;
  u3 << 0.3, -0.5, 0.2;
  c.push_back({"relative_orbit_elliptic",
               std::make_shared<RelativeOrbitModel>(elliptic_chief(), 80.0), x6, u3, 1234.5});
  Eigen::VectorXd xa(6);
  xa << 0.3, -0.5, 0.2, 0.05, -0.02, 0.03;
  c.push_back({"attitude", std::make_shared<AttitudeModel>(inertia()), xa, u3, 0.0});
  x12 << x6, xa;
  u6 << u3, 0.01, -0.02, 0.03;
  c.push_back(
      {"spacecraft",
       std::shared_ptr<DynamicsModel>(make_spacecraft_model(elliptic_chief(), {100.0, inertia()})),
       x12, u6, 400.0});
  Eigen::MatrixXd A(3, 3), B(3, 2);
  A << 0.0, 1.0, 0.0, -2.0, -0.1, 0.5, 0.3, 0.0, -1.0;
  B << 0.0, 1.0, 1.0, 0.0, 0.5, -0.5;
  Eigen::VectorXd xl(3), ul(2);
  xl << 1.0, -2.0, 0.5;
  ul << 0.3, -0.7;
  c.push_back({"linear", std::make_shared<LinearModel>(A, B), xl, ul, 0.0});
  Eigen::VectorXd xd(4), ud(2);
  xd << 1.0, 2.0, -0.3, 0.4;
  ud << 0.2, -0.1;
  c.push_back(
      {"double_integrator", std::make_shared<LinearModel>(make_double_integrator(2)), xd, ud, 0.0});
  std::vector<std::unique_ptr<AugmentedState>> aug;
  aug.push_back(std::make_unique<ThrustImpulseState>(0, 1e-3));
  Eigen::VectorXd x13(13);
  x13 << x12, 2.5;
  c.push_back({"spacecraft_with_impulse",
               std::make_shared<AugmentedModel>(
                   make_spacecraft_model(elliptic_chief(), {100.0, inertia()}), std::move(aug)),
               x13, u6, 400.0});
  return c;
}

void PrintTo(const Case& c, std::ostream* os) {
  *os << c.name;
}

class ModelJacobians : public ::testing::TestWithParam<Case> {};

TEST_P(ModelJacobians, MatchCentralDifferences) {
  const Case& c = GetParam();
  const DynamicsModel& m = *c.model;
  const int n = m.state_dim(), nu = m.control_dim();
  Eigen::MatrixXd A(n, n), B(n, nu);
  A.setConstant(42.0);  // must be assigned completely
  B.setConstant(42.0);
  m.jacobians(c.t, c.x, c.u, A, B);
  auto f_of_x = [&](const Eigen::VectorXd& x) {
    Eigen::VectorXd xd(n);
    m.dynamics(c.t, x, c.u, xd);
    return xd;
  };
  auto f_of_u = [&](const Eigen::VectorXd& u) {
    Eigen::VectorXd xd(n);
    m.dynamics(c.t, c.x, u, xd);
    return xd;
  };
  EXPECT_LE(test::worst_excess(A, test::central_difference(f_of_x, c.x), 1e-10, 1e-6), 0.0)
      << "A =\n"
      << A << "\nFD =\n"
      << test::central_difference(f_of_x, c.x);
  EXPECT_LE(test::worst_excess(B, test::central_difference(f_of_u, c.u), 1e-10, 1e-6), 0.0)
      << "B =\n"
      << B << "\nFD =\n"
      << test::central_difference(f_of_u, c.u);
}

TEST_P(ModelJacobians, Rk4DiscretisationJacobiansMatchCentralDifferences) {
  const Case& c = GetParam();
  const DynamicsModel& m = *c.model;
  const int n = m.state_dim(), nu = m.control_dim();
  Rk4Discretization rk4(m);
  // Larger FD step than for f: the map's values (positions ~ 300 m) carry
  // roundoff eps |F| / step, 3.5e-8 at step 1e-6 but 3.5e-10 at 1e-4; the
  // fourth-order formula keeps the truncation error below that.
  const double fd_step = 1e-4;
  for (double h : {1.0, 10.0}) {
    Eigen::VectorXd x_next(n), x_next_plain(n);
    Eigen::MatrixXd Ad(n, n), Bd(n, nu);
    rk4.step_with_jacobians(c.t, h, c.x, c.u, x_next, Ad, Bd);
    std::vector<Eigen::VectorXd> stages(4, Eigen::VectorXd(n));
    Eigen::MatrixXd dX_dx(n, n), dX_du(n, nu);
    for (int s = 0; s < 4; ++s) rk4.stage(s, stages[s], dX_dx, dX_du);
    rk4.step(c.t, h, c.x, c.u, x_next_plain);
    EXPECT_EQ(x_next, x_next_plain);
    // The value-only step leaves the same stage states (a quadrature's value
    // without derivatives reads them).
    Eigen::VectorXd X_s(n);
    for (int s = 0; s < 4; ++s) {
      rk4.stage_state(s, X_s);
      EXPECT_EQ(X_s, stages[s]) << "stage " << s;
    }
    auto F_of_x = [&](const Eigen::VectorXd& x) {
      Eigen::VectorXd y(n);
      rk4.step(c.t, h, x, c.u, y);
      return y;
    };
    auto F_of_u = [&](const Eigen::VectorXd& u) {
      Eigen::VectorXd y(n);
      rk4.step(c.t, h, c.x, u, y);
      return y;
    };
    const Eigen::MatrixXd Ad_fd = test::central_difference4(F_of_x, c.x, fd_step);
    const Eigen::MatrixXd Bd_fd = test::central_difference4(F_of_u, c.u, fd_step);
    EXPECT_LE(test::worst_excess(Ad, Ad_fd, 1e-8, 1e-6), 0.0) << "h=" << h << "\nAd =\n"
                                                              << Ad << "\nFD =\n"
                                                              << Ad_fd;
    EXPECT_LE(test::worst_excess(Bd, Bd_fd, 1e-8, 1e-6), 0.0) << "h=" << h << "\nBd =\n"
                                                              << Bd << "\nFD =\n"
                                                              << Bd_fd;
  }
}

// Against central differences of the whole weighted Jacobian with the
// models' own steps (1e-6 max(1, |w_j|)), to roundoff against the
// derivatives' scale; a model with its own structure (a stack, a linear
// model) also gives the generic differences, to roundoff.
TEST_P(ModelJacobians, WeightedHessianMatchesDifferencesOfTheWeightedJacobian) {
  const Case& c = GetParam();
  const DynamicsModel& m = *c.model;
  const int n = m.state_dim(), nu = m.control_dim();
  const Eigen::VectorXd a = Eigen::VectorXd::LinSpaced(n, -1.0, 2.0);
  Eigen::MatrixXd H(n + nu, n + nu), H_generic(n + nu, n + nu);
  H.setConstant(42.0);  // must be assigned completely
  m.weighted_hessian(c.t, c.x, c.u, a, H);
  m.DynamicsModel::weighted_hessian(c.t, c.x, c.u, a, H_generic);
  const Eigen::MatrixXd H_ref = test::model_weighted_hessian_reference(m, c.t, c.x, c.u, a);
  const double scale = test::derivative_scale(H_ref);
  EXPECT_LE(test::worst_excess(H, H_ref, 1e-8 * scale, 0.0), 0.0) << "H =\n"
                                                                  << H << "\nFD =\n"
                                                                  << H_ref;
  EXPECT_LE(test::worst_excess(H, H_generic, 1e-8 * scale, 0.0), 0.0) << "H =\n"
                                                                      << H << "\ngeneric =\n"
                                                                      << H_generic;
}

// The stage sum against differences of the RK4 step's exact weighted
// gradient.
TEST_P(ModelJacobians, Rk4WeightedHessianMatchesDifferencesOfTheStepsWeightedGradient) {
  const Case& c = GetParam();
  const DynamicsModel& m = *c.model;
  const int n = m.state_dim(), nu = m.control_dim();
  Rk4Discretization rk4(m);
  const Eigen::VectorXd weights = Eigen::VectorXd::LinSpaced(n, -1.0, 2.0);
  for (double h : {1.0, 10.0}) {
    Eigen::MatrixXd H(n + nu, n + nu);
    H.setConstant(42.0);
    rk4.weighted_hessian(c.t, h, c.x, c.u, weights, H);
    const Eigen::MatrixXd H_ref =
        test::rk4_weighted_hessian_reference(m, c.t, h, c.x, c.u, weights, 1e-4);
    EXPECT_LE(test::worst_excess(H, H_ref, 1e-7 * test::derivative_scale(H_ref), 1e-6), 0.0)
        << "h=" << h << "\nH =\n"
        << H << "\nFD =\n"
        << H_ref;
  }
}

INSTANTIATE_TEST_SUITE_P(AllModels, ModelJacobians, ::testing::ValuesIn(cases()),
                         [](const auto& info) { return info.param.name; });

// Time-varying scalar model xdot = cos(t) x + u: a stage evaluated at the
// wrong time changes dF/dx, so this pins the RK4 stage times.
class TimeVaryingScalar final : public DynamicsModel {
 public:
  const VectorLayout& state_layout() const override { return layout_; }
  const VectorLayout& control_layout() const override { return layout_; }
  void dynamics(double t, const VecRef& x, const VecRef& u, VecOut xdot) const override {
    xdot(0) = std::cos(t) * x(0) + u(0);
  }
  void jacobians(double t, const VecRef&, const VecRef&, MatOut A, MatOut B) const override {
    A(0, 0) = std::cos(t);
    B(0, 0) = 1.0;
  }

 private:
  VectorLayout layout_{{{"x", 1, "1"}}};
};

TEST(Rk4, StageTimesOfATimeVaryingModel) {
  const TimeVaryingScalar model;
  Rk4Discretization rk4(model);
  const double t = 0.3, h = 0.5;
  Eigen::VectorXd x(1), u(1), y(1);
  x << 1.0;
  u << 0.0;
  Eigen::MatrixXd Ad(1, 1), Bd(1, 1);
  rk4.step_with_jacobians(t, h, x, u, y, Ad, Bd);
  // Hand-expanded RK4 of the linear ODE: dF/dx = 1 + h/6 (a1 + 2 a2 (1 + h/2 a1)
  // + 2 a3 (1 + h/2 a2 (1 + h/2 a1)) + a4 (1 + h a3 (1 + h/2 a2 (1 + h/2 a1)))).
  const double a1 = std::cos(t), a2 = std::cos(t + h / 2), a4 = std::cos(t + h);
  const double k2 = a2 * (1 + h / 2 * a1), k3 = a2 * (1 + h / 2 * k2), k4 = a4 * (1 + h * k3);
  EXPECT_NEAR(Ad(0, 0), 1 + h / 6 * (a1 + 2 * k2 + 2 * k3 + k4), 1e-15);
  EXPECT_NEAR(y(0), Ad(0, 0), 1e-15);  // linear in x with u = 0
}

TEST(Rk4, IsFourthOrderAccurate) {
  // Harmonic oscillator: exact solution cos/sin; the global error falls 16x per halving.
  Eigen::MatrixXd A(2, 2), B(2, 1);
  A << 0.0, 1.0, -1.0, 0.0;
  B << 0.0, 1.0;
  const LinearModel model(A, B);
  Rk4Discretization rk4(model);
  auto error = [&](int steps) {
    Eigen::VectorXd x(2), u = Eigen::VectorXd::Zero(1), y(2);
    x << 1.0, 0.0;
    const double h = 2.0 / steps;
    for (int k = 0; k < steps; ++k) {
      rk4.step(k * h, h, x, u, y);
      x = y;
    }
    return std::abs(x(0) - std::cos(2.0));
  };
  EXPECT_NEAR(error(20) / error(40), 16.0, 1.0);
}

// The named offsets of a spacecraft's state and control are its layouts'.
TEST(SpacecraftLayout, NamedOffsetsAreTheLayoutsBlocks) {
  const VectorLayout x = spacecraft_state_layout(), u = spacecraft_control_layout();
  EXPECT_EQ(x.offset_of("r_DC_H_m"), spacecraft::kPosition);
  EXPECT_EQ(x.offset_of("v_DC_H_m_s"), spacecraft::kVelocity);
  EXPECT_EQ(x.offset_of("sigma_BN"), spacecraft::kAttitude);
  EXPECT_EQ(x.offset_of("omega_BN_B_rad_s"), spacecraft::kBodyRate);
  EXPECT_EQ(x.size(), spacecraft::kStateDim);
  EXPECT_EQ(u.offset_of("thrust_H_N"), spacecraft::kThrust);
  EXPECT_EQ(u.offset_of("torque_B_N_m"), spacecraft::kTorque);
  EXPECT_EQ(u.size(), spacecraft::kControlDim);
}

}  // namespace
}  // namespace wolf
