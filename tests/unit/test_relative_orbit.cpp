// Relative translational motion checked against independent references:
// exact two-body propagation of chief and deputy (nonlinear model) and the
// Clohessy-Wiltshire closed form (small separations, circular chief).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "../support/two_body.hpp"
#include "wolf/dynamics/chief_orbit.hpp"
#include "wolf/dynamics/relative_orbit_model.hpp"
#include "wolf/sim/truth_simulator.hpp"

namespace wolf {
namespace {

KeplerElements leo(double e) {
  KeplerElements el;
  el.semi_major_axis_m = 6878137.0;
  el.eccentricity = e;
  el.inclination_rad = 97.4 * std::numbers::pi / 180.0;
  el.raan_rad = 0.3;
  el.arg_periapsis_rad = 0.7;
  el.true_anomaly_rad = 0.2;
  return el;
}

// Propagates the relative-motion model with zero thrust through CVODE.
TruthResult propagate_relative(const ChiefOrbit& chief, const Eigen::VectorXd& x0, double tf,
                               double dt_out) {
  const RelativeOrbitModel model(chief, 100.0);
  const PiecewiseConstantControl coast(3, {});
  IntegratorSettings settings;
  settings.rtol = 1e-12;
  settings.atol = 1e-10;
  return simulate_truth({{&model, &coast, nullptr, x0}}, 0.0, tf, dt_out, settings);
}

class RelativeVsTwoBody : public ::testing::TestWithParam<double> {};

TEST_P(RelativeVsTwoBody, MatchesTwoInertialOrbitsWithinOneMillimetreOverAnOrbit) {
  const ChiefOrbit chief(leo(GetParam()));
  const double mu = chief.elements().mu_m3_s2;
  Eigen::VectorXd x0(6);
  x0 << 400.0, -800.0, 300.0, 0.05, -0.9, 0.2;  // ~1 km separation
  ASSERT_NEAR(x0.head<3>().norm(), 943.4, 1.0);

  const double period = chief.period_s();
  const TruthResult truth = propagate_relative(chief, x0, period, period / 50.0);
  ASSERT_EQ(truth.status, SimStatus::kSuccess) << truth.message;

  const ChiefState c0 = chief.at(0.0);
  const test::InertialState chief0{c0.r_CN_N, c0.v_CN_N};
  const test::InertialState deputy0 = test::from_hill(chief0, {x0.head<3>(), x0.tail<3>()});
  double worst_m = 0.0;
  for (Eigen::Index k = 0; k < truth.t_s.size(); ++k) {
    const double t = truth.t_s(k);
    const test::InertialState ref = test::hill_relative(test::kepler_propagate(mu, chief0, t),
                                                        test::kepler_propagate(mu, deputy0, t));
    worst_m = std::max(worst_m, (truth.agents[0].x.row(k).head<3>().transpose() - ref.r).norm());
    EXPECT_LT((truth.agents[0].x.row(k).tail<3>().transpose() - ref.v).norm(), 1e-6) << "t=" << t;
  }
  EXPECT_LT(worst_m, 1e-3);
  // The separation really evolves nonlinearly: far from the start point.
  EXPECT_GT((truth.agents[0].x.bottomRows(1).leftCols(3).transpose() - x0.head<3>()).norm(), 10.0);
}

INSTANTIATE_TEST_SUITE_P(CircularAndElliptic, RelativeVsTwoBody, ::testing::Values(0.0, 0.1));

// Clohessy-Wiltshire state transition for a circular chief with mean motion n.
Eigen::VectorXd clohessy_wiltshire(const Eigen::VectorXd& x0, double n, double t) {
  const double s = std::sin(n * t), c = std::cos(n * t);
  const double x = x0(0), y = x0(1), z = x0(2), vx = x0(3), vy = x0(4), vz = x0(5);
  Eigen::VectorXd xt(6);
  xt << (4.0 - 3.0 * c) * x + s / n * vx + 2.0 / n * (1.0 - c) * vy,
      6.0 * (s - n * t) * x + y - 2.0 / n * (1.0 - c) * vx + (4.0 * s - 3.0 * n * t) / n * vy,
      z * c + vz / n * s, 3.0 * n * s * x + c * vx + 2.0 * s * vy,
      -6.0 * n * (1.0 - c) * x - 2.0 * s * vx + (4.0 * c - 3.0) * vy, -z * n * s + vz * c;
  return xt;
}

double worst_cw_error(double scale_m) {
  const ChiefOrbit chief(leo(0.0));
  const double n = chief.mean_motion_rad_s();
  Eigen::VectorXd x0(6);
  x0 << 0.4, -0.8, 0.3, 0.2 * n, -0.5 * n, 0.3 * n;
  x0 *= scale_m;
  const TruthResult truth = propagate_relative(chief, x0, chief.period_s(), 60.0);
  EXPECT_EQ(truth.status, SimStatus::kSuccess);
  double worst = 0.0;
  for (Eigen::Index k = 0; k < truth.t_s.size(); ++k)
    worst = std::max(worst, (truth.agents[0].x.row(k).head<3>().transpose() -
                             clohessy_wiltshire(x0, n, truth.t_s(k)).head<3>())
                                .norm());
  return worst;
}

TEST(RelativeOrbit, ReducesToClohessyWiltshireForSmallSeparations) {
  const double err_10m = worst_cw_error(10.0);
  const double err_20m = worst_cw_error(20.0);
  // Second-order gravity terms ~ (3/2) n^2 rho^2 / r_C acting over one period
  // T give an error of order (3/2) (rho^2 / r_C) (n T)^2 = 8.6e-4 m at 10 m.
  const double rho = 10.0, r_C = 6878137.0;
  EXPECT_LT(err_10m, 1.5 * rho * rho / r_C * 4.0 * std::numbers::pi * std::numbers::pi);
  // The remaining difference is the quadratic nonlinearity: it scales as rho^2.
  EXPECT_NEAR(err_20m / err_10m, 4.0, 0.2);
}

TEST(ChiefOrbit, HillFrameMapsRoundTrip) {
  const ChiefOrbit chief(leo(0.1));
  const ChiefState c = chief.at(777.0);
  const Eigen::Vector3d r(10.0, -20.0, 5.0), v(0.1, 0.2, -0.3);
  Eigen::Vector3d rN, vN, r2, v2;
  hill_to_inertial(c, r, v, rN, vN);
  inertial_to_hill(c, rN, vN, r2, v2);
  EXPECT_LT((r2 - r).norm(), 1e-8);
  EXPECT_LT((v2 - v).norm(), 1e-11);
  // Against the test's independent map.
  const test::InertialState ref = test::hill_relative({c.r_CN_N, c.v_CN_N}, {rN, vN});
  EXPECT_LT((ref.r - r).norm(), 1e-8);
  EXPECT_LT((ref.v - v).norm(), 1e-11);
}

TEST(ChiefOrbit, FollowsKeplerPropagation) {
  const ChiefOrbit chief(leo(0.1));
  const ChiefState c0 = chief.at(0.0);
  for (double t : {100.0, 2000.0, 5000.0}) {
    const ChiefState c = chief.at(t);
    const test::InertialState ref =
        test::kepler_propagate(chief.elements().mu_m3_s2, {c0.r_CN_N, c0.v_CN_N}, t);
    EXPECT_LT((c.r_CN_N - ref.r).norm(), 1e-5) << t;
    EXPECT_LT((c.v_CN_N - ref.v).norm(), 1e-8) << t;
  }
}

}  // namespace
}  // namespace wolf
