// Physics of the two space games against closed forms and finite
// differences: antenna gain, SINR limits, occlusion, power, battery and safe
// mode, detection intensity.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <numbers>
#include <numeric>

#include "../support/finite_difference.hpp"
#include "wolf/dynamics/linear_model.hpp"
#include "wolf/dynamics/spacecraft_model.hpp"
#include "wolf/games/jamming/model.hpp"
#include "wolf/games/jamming/plugin.hpp"
#include "wolf/games/keep_out/constraint.hpp"
#include "wolf/games/sun_blocking/model.hpp"
#include "wolf/games/sun_blocking/plugin.hpp"
#include "wolf/runner/game_run.hpp"

namespace wolf {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

ChiefOrbit equatorial_chief() {
  KeplerElements el;
  el.semi_major_axis_m = 6878137.0;
  return ChiefOrbit(el);
}

std::vector<Player> two_spacecraft(const ChiefOrbit& chief) {
  std::vector<Player> players(2);
  for (auto& p : players) {
    p.model = std::shared_ptr<DynamicsModel>(
        make_spacecraft_model(chief, {100.0, Eigen::Vector3d(10, 12, 8).asDiagonal()}));
    p.x0 = Eigen::VectorXd::Zero(12);
  }
  return players;
}

// MRP whose body x axis points along v_H at time t.
Eigen::Vector3d pointing_mrp(const ChiefOrbit& chief, double t, const Eigen::Vector3d& v_H) {
  const Eigen::Vector3d v_N = chief.at(t).dcm_HN.transpose() * v_H.normalized();
  const Eigen::Vector3d axis = Eigen::Vector3d::UnitX().cross(v_N);
  const double angle = std::acos(std::clamp(v_N.x(), -1.0, 1.0));
  if (axis.norm() < 1e-12) return Eigen::Vector3d::Zero();
  return mrp::from_axis_angle(axis.normalized(), angle);
}

// A term's value, gradient and Hessian (as FALCON takes them) are finite.
void expect_finite_term(const CostTerm& term, double t, const Eigen::VectorXd& w,
                        const std::string& where) {
  Eigen::VectorXd g(w.size());
  Eigen::MatrixXd H(w.size(), w.size());
  std::vector<int> all(static_cast<std::size_t>(w.size()));
  std::iota(all.begin(), all.end(), 0);
  term.stage_gradient(t, w, g);
  term.stage_hessian(t, w, all, H);
  EXPECT_TRUE(std::isfinite(term.stage_value(t, w))) << where;
  EXPECT_TRUE(g.allFinite()) << where;
  EXPECT_TRUE(H.allFinite()) << where;
}

void expect_finite_row(const ConstraintFunction& row, double t, const Eigen::VectorXd& w,
                       const std::string& where) {
  Eigen::VectorXd c(row.dim());
  Eigen::MatrixXd J(row.dim(), w.size());
  row.value(t, w, c);
  row.jacobian(t, w, J);
  EXPECT_TRUE(c.allFinite()) << where;
  EXPECT_TRUE(J.allFinite()) << where;
}

// Stage vectors far outside what a game flies: separations up to 1e9 m,
// MRPs up to 1e3 (a body near 360 deg), thrusts up to 1e6 N, body rates up
// to 1e6 rad/s, around a base vector.
std::vector<std::pair<std::string, Eigen::VectorXd>> extreme_stages(const Eigen::VectorXd& base,
                                                                    int x_other, int x_self,
                                                                    int u_self) {
  std::vector<std::pair<std::string, Eigen::VectorXd>> out;
  const Eigen::Vector3d dirs[] = {Eigen::Vector3d::UnitX(), Eigen::Vector3d(0.3, -1.0, 0.2)};
  for (double d : {33.0, 100.0, 1e3, 1e6, 1e9})
    for (const auto& dir : dirs) {
      Eigen::VectorXd w = base;
      w.segment<3>(x_other) += d * dir.normalized();
      out.emplace_back("offset " + std::to_string(d) + " m", w);
    }
  for (double s : {0.999, 2.0, 1e3}) {
    Eigen::VectorXd w = base;
    w.segment<3>(x_self + 6) = s * Eigen::Vector3d(1.0, -2.0, 0.5).normalized();
    w.segment<3>(x_other + 6) = -s * Eigen::Vector3d::UnitZ();
    out.emplace_back("|sigma| " + std::to_string(s), w);
  }
  for (double f : {1e-12, 1.0, 1e6}) {
    Eigen::VectorXd w = base;
    w.segment<3>(u_self) = f * Eigen::Vector3d(0.6, 0.0, -0.8);
    w.segment<3>(x_self + 9) = 1e6 * Eigen::Vector3d::UnitY();
    out.emplace_back("thrust " + std::to_string(f) + " N", w);
  }
  return out;
}

TEST(Geometry, EarthShadowIsTheAntiSunCylinder) {
  const Eigen::Vector3d s = Eigen::Vector3d(1.0, 2.0, -0.5).normalized();
  const Eigen::Vector3d side = s.cross(Eigen::Vector3d::UnitZ()).normalized();
  EXPECT_TRUE(in_earth_shadow(-7e6 * s, s));
  EXPECT_FALSE(in_earth_shadow(7e6 * s, s));
  EXPECT_TRUE(in_earth_shadow(-7e6 * s + 6.3e6 * side, s));
  EXPECT_FALSE(in_earth_shadow(-7e6 * s + 6.4e6 * side, s));
}

// A body axis in H is dcm_HN [BN]' axis, for MRPs inside and outside the
// unit sphere (the shadow set describes the same attitude, so the same axis).
TEST(Geometry, BodyAxisIsTheTransposedDcmAppliedToTheAxis) {
  const Eigen::Matrix3d dcm_HN =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1.0, -2.0, 0.5).normalized()).toRotationMatrix();
  const Eigen::Vector3d axis = Eigen::Vector3d(0.3, -0.4, 0.866).normalized();
  for (const Eigen::Vector3d& sigma :
       {Eigen::Vector3d(0.0, 0.0, 0.0), Eigen::Vector3d(0.1, -0.3, 0.2),
        Eigen::Vector3d(-0.6, 0.5, 0.4), Eigen::Vector3d(2.0, -1.0, 0.5)}) {
    const Eigen::Vector3d expected = dcm_HN * mrp::dcm_BN(sigma).transpose() * axis;
    EXPECT_LT((body_axis_H<double>(dcm_HN, sigma, axis) - expected).norm(), 1e-15);
    if (sigma.norm() > 0.0) {
      EXPECT_LT((body_axis_H<double>(dcm_HN, mrp::shadow(sigma), axis) - expected).norm(), 1e-14);
    }
  }
}

TEST(Geometry, GroundStationTurnsWithTheEarth) {
  GroundStation g;
  g.latitude_rad = 40.0 * kDeg;
  g.longitude_rad = -105.0 * kDeg;
  g.altitude_m = 1600.0;
  const Eigen::Vector3d r0 = g.position_N(0.0);
  const double sidereal_day = 2.0 * std::numbers::pi / GroundStation::kEarthRate_rad_s;
  EXPECT_LT((g.position_N(sidereal_day) - r0).norm(), 1e-6);
  EXPECT_NEAR(r0.z(), g.position_N(3600.0).z(), 1e-6);                  // rotation about N z
  EXPECT_NEAR(std::asin(r0.z() / r0.norm()), 40.0 * kDeg, 0.2 * kDeg);  // geocentric ~ geodetic
  EXPECT_NEAR(r0.norm(), 6369e3 + 1600.0, 5e3);
}

TEST(Antenna, HalfPowerAtHalfTheBeamWidth) {
  for (double g_min : {0.0, 0.01, 0.2}) {
    const double beta = gain_beta(40.0 * kDeg, g_min);
    EXPECT_NEAR(antenna_gain(std::cos(20.0 * kDeg), g_min, beta), 0.5, 1e-14);
    EXPECT_DOUBLE_EQ(antenna_gain(1.0, g_min, beta), 1.0);
    EXPECT_LT(antenna_gain(-1.0, g_min, beta), g_min + 1e-6);
  }
  EXPECT_THROW(gain_beta(0.5, 0.5), std::invalid_argument);
}

class JammingFixture : public ::testing::Test {
 protected:
  JammingFixture()
      : chief_(equatorial_chief()), players_(two_spacecraft(chief_)), layout_(players_) {
    station_.latitude_rad = 0.0;
    station_.longitude_rad = 10.0 * kDeg;
    params_.target_beta = gain_beta(60.0 * kDeg, params_.g_min);
    params_.jammer_beta = gain_beta(30.0 * kDeg, params_.g_min);
    params_.sigma_r = 100.0;
    params_.d_eq_m = 300.0;
    params_.d_eps_m = 1.0;
    params_.rf_rate_at_ref_per_s = 0.01;
    params_.rf_ref_range_m = 100.0;
    params_.thruster_rate_per_m_s2_s = 1.0;
  }
  // Stage vector: target at the origin pointing at the station; jammer at r_J
  // pointing at the target.
  Eigen::VectorXd stage(double t, const Eigen::Vector3d& r_J) const {
    const ChiefState c = chief_.at(t);
    const Eigen::Vector3d r_G = c.dcm_HN * (station_.position_N(t) - c.r_CN_N);
    Eigen::VectorXd w = Eigen::VectorXd::Zero(layout_.nw());
    w.segment<3>(6) = pointing_mrp(chief_, t, r_G);
    w.segment<3>(12) = r_J;
    w.segment<3>(18) = pointing_mrp(chief_, t, -r_J);
    return w;
  }
  Eigen::Vector3d station_direction(double t) const {
    const ChiefState c = chief_.at(t);
    return (c.dcm_HN * (station_.position_N(t) - c.r_CN_N)).normalized();
  }
  ChiefOrbit chief_;
  std::vector<Player> players_;
  JointLayout layout_;
  GroundStation station_;
  JammingParameters params_;
};

TEST_F(JammingFixture, SinrLimits) {
  params_.d_eps_m = 1e-6;  // the closed forms are for the unsmoothed range
  const JammingModel model(layout_, chief_, station_, params_);
  const double t = 100.0;
  // Jammer far away: the unjammed ratio (target on the station).
  const auto far = model.evaluate<double>(t, stage(t, Eigen::Vector3d(0.0, 0.0, 1e7)));
  EXPECT_NEAR(far.c_Tg, 1.0, 1e-12);
  EXPECT_NEAR(far.sinr, params_.sigma_r, 1e-6 * params_.sigma_r);
  // Jammer on the target's boresight (towards the station) at d_eq, pointing
  // at the target: SINR = sigma_r / (1 + sigma_r d_eq^2 / (d_eq^2 + eps^2)).
  const Eigen::Vector3d r_J = params_.d_eq_m * station_direction(t);
  const auto q = model.evaluate<double>(t, stage(t, r_J));
  EXPECT_NEAR(q.c_JT, 1.0, 1e-9);
  const double d2 = params_.d_eq_m * params_.d_eq_m;
  const double closed = params_.sigma_r / (1.0 + params_.sigma_r);
  EXPECT_NEAR(q.sinr, closed, 1e-6 * closed);
  EXPECT_NEAR(q.range_m, params_.d_eq_m, 1e-9);
  // Detection: RF intercept with the boresight on, scaled by (d_ref / d)^2.
  EXPECT_NEAR(q.detection_rate_per_s, 0.01 * 1e4 / d2, 1e-12);
}

// The pointing cosines use the unit line of sight whatever d_eps smooths in
// the range laws: a jammer 20 m out on the target's boresight, pointing at
// it, has c_JT = c_TJ = 1 (they were 1 - eps^2 / (2 d^2) = 1 - 1.25e-3).
TEST_F(JammingFixture, PointingCosinesUseTheUnitLineOfSight) {
  ASSERT_EQ(params_.d_eps_m, 1.0);
  const JammingModel model(layout_, chief_, station_, params_);
  const double t = 100.0;
  const auto q = model.evaluate<double>(t, stage(t, 20.0 * station_direction(t)));
  EXPECT_NEAR(q.c_JT, 1.0, 1e-12);
  EXPECT_NEAR(q.c_TJ, 1.0, 1e-12);
  EXPECT_NEAR(q.range_m, 20.0, 1e-9);
}

TEST_F(JammingFixture, DerivativesMatchFiniteDifferences) {
  auto model = std::make_shared<JammingModel>(layout_, chief_, station_, params_);
  const AutoDiffStageCost<SinrStage> sinr(SinrStage{model}, 1.0);
  const AutoDiffConstraint<DetectionRate> rate(DetectionRate{model});
  const double t = 50.0;
  Eigen::VectorXd w = stage(t, Eigen::Vector3d(-80.0, 120.0, 30.0));
  w.segment<3>(12 + 12) << 0.3, -0.2, 0.1;  // jammer thrust
  w.segment<3>(6) += Eigen::Vector3d(0.05, -0.03, 0.02);
  Eigen::VectorXd g(w.size());
  sinr.stage_gradient(t, w, g);
  auto f = [&](const Eigen::VectorXd& v) {
    return Eigen::VectorXd::Constant(1, sinr.stage_value(t, v));
  };
  EXPECT_LE(test::worst_excess(g.transpose(), test::central_difference(f, w), 1e-8, 1e-6), 0.0);
  Eigen::MatrixXd J(1, w.size());
  rate.jacobian(t, w, J);
  auto fr = [&](const Eigen::VectorXd& v) {
    Eigen::VectorXd c(1);
    rate.value(t, v, c);
    return c;
  };
  EXPECT_LE(test::worst_excess(J, test::central_difference(fr, w), 1e-10, 1e-6), 0.0);
}

// A term's Hessian block in requested stage indices (any order, inputs or
// not) is the derivative of its exact gradient there: central differences
// of stage_gradient, and zero in a row or column the term does not read. At
// this stage the jammer points exactly at the target (c_JT rounds to 1 and
// above within 3e-6 m), where a gain cut to 1 above c = 1 lost 37 % of the
// curvature in the target's position.
TEST_F(JammingFixture, TheHessianBlockIsTheGradientsDerivativeInTheRequestedIndices) {
  auto model = std::make_shared<JammingModel>(layout_, chief_, station_, params_);
  const AutoDiffStageCost<SinrStage> sinr(SinrStage{model}, 1.0);
  const double t = 50.0;
  Eigen::VectorXd w = stage(t, Eigen::Vector3d(-80.0, 120.0, 30.0));
  w.segment<3>(12 + 12) << 0.3, -0.2, 0.1;
  w.segment<3>(6) += Eigen::Vector3d(0.05, -0.03, 0.02);
  const std::vector<int> inputs = model->inputs();
  // Three inputs in reverse order and an index the SINR does not read.
  int unread = 0;
  while (std::find(inputs.begin(), inputs.end(), unread) != inputs.end()) ++unread;
  const std::vector<int> indices = {inputs[5], unread, inputs[2], inputs[0]};
  Eigen::MatrixXd H(indices.size(), indices.size());
  sinr.stage_hessian(t, w, indices, H);
  auto gradient = [&](const Eigen::VectorXd& v) {
    Eigen::VectorXd g(v.size());
    sinr.stage_gradient(t, v, g);
    return g;
  };
  const Eigen::MatrixXd full = test::central_difference4(gradient, w, 1e-3);
  for (std::size_t a = 0; a < indices.size(); ++a)
    for (std::size_t b = 0; b < indices.size(); ++b) {
      const double expected = 0.5 * (full(indices[a], indices[b]) + full(indices[b], indices[a]));
      EXPECT_NEAR(H(a, b), expected, 1e-6 * std::max(1.0, std::abs(expected))) << a << "," << b;
      if (indices[a] == unread || indices[b] == unread) {
        EXPECT_EQ(H(a, b), 0.0);
      }
    }
  EXPECT_GT(H.cwiseAbs().maxCoeff(), 0.0);
}

TEST_F(JammingFixture, DetectionIntensityIntegratesTheRate) {
  auto model = std::make_shared<JammingModel>(layout_, chief_, station_, params_);
  const DetectionIntensity intensity(model, layout_);
  // Both spacecraft coast; integrate and compare with a Simpson quadrature
  // of the rate on the recorded states.
  const PiecewiseConstantControl coast(6, {});
  Eigen::VectorXd xT = Eigen::VectorXd::Zero(12), xJ = Eigen::VectorXd::Zero(12);
  xJ.head<3>() << -150.0, 250.0, 20.0;
  xJ(4) = 0.1661;
  xJ.segment<3>(9) << 0.0, 0.0, 0.01;
  IntegratorSettings s;
  s.rtol = s.atol = 1e-11;
  const TruthResult r = simulate_truth({{players_[0].model.get(), &coast, nullptr, xT},
                                        {players_[1].model.get(), &coast, nullptr, xJ}},
                                       {&intensity}, 0.0, 200.0, 0.5, s);
  ASSERT_EQ(r.status, SimStatus::kSuccess);
  double simpson = 0.0;
  for (Eigen::Index k = 0; k + 2 < r.t_s.size(); k += 2) {
    auto rate_at = [&](Eigen::Index j) {
      std::vector<Eigen::VectorXd> x{r.agents[0].x.row(j).transpose(),
                                     r.agents[1].x.row(j).transpose()};
      std::vector<Eigen::VectorXd> u{Eigen::VectorXd::Zero(6), Eigen::VectorXd::Zero(6)};
      Eigen::VectorXd w;
      joint_stage_vector(layout_, x, u, w);
      return model->evaluate<double>(r.t_s(j), w).detection_rate_per_s;
    };
    simpson +=
        (r.t_s(k + 2) - r.t_s(k)) / 6.0 * (rate_at(k) + 4.0 * rate_at(k + 1) + rate_at(k + 2));
  }
  EXPECT_GT(simpson, 1e-3);
  EXPECT_NEAR(r.coupled(r.t_s.size() - 1, 0), simpson, 1e-7 * simpson);
}

TEST_F(JammingFixture, TermsAreFiniteToSecondOrderAtExtremeGeometry) {
  auto model = std::make_shared<JammingModel>(layout_, chief_, station_, params_);
  const AutoDiffStageCost<SinrStage> sinr(SinrStage{model}, 1.0);
  const AutoDiffConstraint<DetectionRate> rate(DetectionRate{model});
  const double t = 100.0;
  const Eigen::VectorXd base = stage(t, Eigen::Vector3d(-150.0, 250.0, 20.0));
  for (const auto& [where, w] : extreme_stages(base, 12, 0, 24 + 6)) {
    expect_finite_term(sinr, t, w, where);
    expect_finite_row(rate, t, w, where);
  }
}

class SunBlockingFixture : public ::testing::Test {
 protected:
  SunBlockingFixture()
      : chief_(equatorial_chief()), players_(two_spacecraft(chief_)), layout_(players_) {
    params_.sun_N = Eigen::Vector3d(0.3, -0.8, 0.5).normalized();
    params_.disk_radius_m = 3.0;
    params_.delta_lambda_m = 0.5;
    params_.delta_R_m = 0.5;
    params_.sun_rings = 2;
    params_.wing_inner_m = 0.5;
    params_.wing_length_m = 1.0;
    params_.wing_width_m = 1.0;
    params_.efficiency = 0.3;
    params_.bus_power_W = 150.0;
    params_.thrust_power_max_W = 100.0;
  }
  Eigen::Vector3d sun_H(double t) const { return chief_.at(t).dcm_HN * params_.sun_N; }
  // Blocker at r_B with its disk facing the Sun; target at the origin sun-pointing.
  Eigen::VectorXd stage(double t, const Eigen::Vector3d& r_B) const {
    Eigen::VectorXd w = Eigen::VectorXd::Zero(layout_.nw());
    w.segment<3>(0) = r_B;
    w.segment<3>(6) = pointing_mrp(chief_, t, sun_H(t));
    w.segment<3>(18) = pointing_mrp(chief_, t, sun_H(t));
    return w;
  }
  // The battery's energy over [0, t_end_s] (samples every dt_s) with both
  // spacecraft frozen at the stage w (zero-rate models), CVODE at 1e-10.
  static TruthResult frozen_battery(const BatteryEnergy& energy, const Eigen::VectorXd& w,
                                    double t_end_s, double dt_s) {
    const LinearModel frozen(Eigen::MatrixXd::Zero(12, 12), Eigen::MatrixXd::Zero(12, 6));
    const PiecewiseConstantControl none(6, {});
    IntegratorSettings settings;
    settings.rtol = settings.atol = 1e-10;
    return simulate_truth(
        {{&frozen, &none, nullptr, w.head(12)}, {&frozen, &none, nullptr, w.segment(12, 12)}},
        {&energy}, 0.0, t_end_s, dt_s, settings);
  }
  ChiefOrbit chief_;
  std::vector<Player> players_;
  JointLayout layout_;
  SunBlockingParameters params_;
};

TEST_F(SunBlockingFixture, QuadratureWeightsSumToOne) {
  for (int rings : {0, 1, 2, 5}) {
    const SunQuadrature q = solar_disk_quadrature(rings);
    double sum = 0.0;
    for (double w : q.weights) sum += w;
    EXPECT_NEAR(sum, 1.0, 1e-14);
    for (const auto& p : q.points) EXPECT_LE(p.norm(), 1.0);
  }
}

TEST_F(SunBlockingFixture, OcclusionLimits) {
  const SunBlockingModel model(layout_, chief_, params_);
  const double t = 10.0;
  const Eigen::Vector3d s = sun_H(t);
  const Eigen::Vector3d side = s.cross(Eigen::Vector3d::UnitZ()).normalized();
  const auto between = model.evaluate<double>(t, stage(t, 30.0 * s));
  EXPECT_GT(between.kappa_plus, 0.99);
  EXPECT_GT(between.kappa_minus, 0.99);
  const auto behind = model.evaluate<double>(t, stage(t, -30.0 * s));
  EXPECT_LT(behind.kappa_plus, 1e-6);
  const auto far_off = model.evaluate<double>(t, stage(t, 30.0 * s + 20.0 * side));
  EXPECT_LT(far_off.kappa_plus + far_off.kappa_minus, 1e-6);
  // Shifted sideways by about the disk radius: part of the array is shaded.
  double partial_min = 1.0, partial_max = 0.0;
  for (double shift : {2.0, 3.0, 4.0}) {
    const auto q = model.evaluate<double>(t, stage(t, 30.0 * s + shift * side));
    const double mean = 0.5 * (q.kappa_plus + q.kappa_minus);
    partial_min = std::min(partial_min, mean);
    partial_max = std::max(partial_max, mean);
  }
  EXPECT_GT(partial_max, 0.3);
  EXPECT_LT(partial_min, 0.9);
}

TEST_F(SunBlockingFixture, PowerClosedFormWithoutOcclusion) {
  const SunBlockingModel model(layout_, chief_, params_);
  const double t = 10.0;
  const auto q = model.evaluate<double>(t, stage(t, -50.0 * sun_H(t)));
  const double h1 = 0.5 * (1.0 + std::sqrt(1.0 + params_.eps_cos * params_.eps_cos));
  EXPECT_NEAR(q.panel_gain, h1, 1e-12);
  const double p_gen = 0.3 * 1361.0 * h1 * 1.0 * 2.0;
  EXPECT_NEAR(q.p_gen_W, p_gen, 1e-6);
  EXPECT_NEAR(q.p_net_W, p_gen - 150.0, 1e-6);  // no thrust: no thrust power
}

// Every sun-blocking term to second order far from the umbra: the
// occlusion's sigmoids overflowed in their derivatives with the blocker 33 m
// or more off the Sun line (the open-loop game's initial guess then had a
// non-finite linearisation).
TEST_F(SunBlockingFixture, TermsAreFiniteToSecondOrderAtExtremeGeometry) {
  auto model = std::make_shared<SunBlockingModel>(layout_, chief_, params_);
  const AutoDiffStageCost<NetPowerStage> power(NetPowerStage{model}, 1.0);
  BatterySpec battery;
  battery.capacity_J = 1e5;
  const BatteryEnergy energy(model, layout_, battery, std::make_shared<std::optional<double>>());
  const KeepOutConstraint keep_out(layout_, 0, 0, 1, 0, 3, 5.0);
  const double t = 50.0;
  const Eigen::VectorXd base = stage(t, 20.0 * sun_H(t));
  for (const auto& [where, w] : extreme_stages(base, 0, 12, 30)) {
    expect_finite_term(power, t, w, where);
    expect_finite_row(keep_out, t, w, where);
    for (double E : {0.0, 1e-300, 5e4, 1e5, 1e300}) {
      Eigen::VectorXd ydot(1);
      energy.rate(t, {w.head(12), w.segment(12, 12)}, {w.segment(24, 6), w.segment(30, 6)},
                  Eigen::VectorXd::Constant(1, E), ydot);
      EXPECT_TRUE(ydot.allFinite()) << where << ", E = " << E;
    }
  }
}

TEST_F(SunBlockingFixture, OcclusionDerivativesAreSmoothAtTheUmbraEdge) {
  auto model = std::make_shared<SunBlockingModel>(layout_, chief_, params_);
  const AutoDiffStageCost<NetPowerStage> power(NetPowerStage{model}, 1.0);
  const double t = 10.0;
  const Eigen::Vector3d s = sun_H(t), side = s.cross(Eigen::Vector3d::UnitZ()).normalized();
  for (double shift : {0.0, 3.0, 4.2, 6.0}) {  // inside, at and past the edge
    Eigen::VectorXd w = stage(t, 30.0 * s + shift * side);
    w.segment<3>(30) << 0.2, 0.1, -0.1;  // target thrust
    Eigen::VectorXd g(w.size());
    power.stage_gradient(t, w, g);
    auto f = [&](const Eigen::VectorXd& v) {
      return Eigen::VectorXd::Constant(1, power.stage_value(t, v));
    };
    // Two step sizes agree with the exact gradient: the smoothing is resolved.
    EXPECT_LE(test::worst_excess(g.transpose(), test::central_difference(f, w, 1e-6), 1e-5, 1e-5),
              0.0)
        << "shift " << shift;
    EXPECT_LE(test::worst_excess(g.transpose(), test::central_difference(f, w, 1e-5), 1e-4, 1e-4),
              0.0)
        << "shift " << shift;
  }
}

TEST_F(SunBlockingFixture, BatteryIntegratesConstantNetPowerAndEntersSafeMode) {
  // Sun along the equatorial chief's orbit normal: fixed in H, so with frozen
  // states the blocker stays on the Sun line and the target is shaded
  // (P_net = -P_bus) throughout.
  params_.sun_N = Eigen::Vector3d::UnitZ();
  auto model = std::make_shared<SunBlockingModel>(layout_, chief_, params_);
  const double t0 = 0.0;
  const Eigen::Vector3d s = sun_H(t0);
  const Eigen::VectorXd w0 = stage(t0, 30.0 * s);
  const double p_net = model->evaluate<double>(t0, w0).p_net_W;
  ASSERT_NEAR(p_net, -150.0, 1.0);
  BatterySpec battery;
  battery.capacity_J = 1e5;
  battery.initial_soc = 0.5;
  battery.safe_mode_soc = 0.3;
  auto safe = std::make_shared<std::optional<double>>();
  const BatteryEnergy energy(model, layout_, battery, safe);
  const TruthResult r = frozen_battery(energy, w0, 200.0, 10.0);
  ASSERT_EQ(r.status, SimStatus::kSuccess);
  const double p = r.coupled(1, 0) - r.coupled(0, 0);  // energy per 10 s
  for (Eigen::Index k = 0; k < r.t_s.size(); ++k)
    EXPECT_NEAR(r.coupled(k, 0), 5e4 + p_net * r.t_s(k), 1e-4) << r.t_s(k);
  EXPECT_NEAR(p, p_net * 10.0, 1e-6);
  // Safe mode when the charge reaches 30 %: (0.5 - 0.3) 1e5 J / 150 W.
  ASSERT_TRUE(safe->has_value());
  EXPECT_NEAR(**safe, 0.2e5 / -p_net, 1e-3);
  ASSERT_EQ(r.coupled_events.size(), 1u);

  // From 0.5 % charge the same load empties the battery within 4 s; it then
  // stays empty (at most 1 mJ) and never turns negative.
  battery.initial_soc = 0.005;
  const BatteryEnergy low(model, layout_, battery, std::make_shared<std::optional<double>>());
  const TruthResult e = frozen_battery(low, w0, 200.0, 10.0);
  ASSERT_EQ(e.status, SimStatus::kSuccess);
  EXPECT_GE(e.coupled.col(0).minCoeff(), 0.0);
  EXPECT_LT(e.coupled(e.coupled.rows() - 1, 0), 1e-3);
}

// A full battery in the Sun stays full: the charge never passes the capacity
// (the clamp was a sigmoid centred at the capacity: 100.5 % after 60 s from
// 99.9 %).
TEST_F(SunBlockingFixture, AFullBatteryInTheSunNeverChargesBeyondItsCapacity) {
  params_.sun_N = Eigen::Vector3d::UnitZ();
  auto model = std::make_shared<SunBlockingModel>(layout_, chief_, params_);
  const Eigen::VectorXd w0 = stage(0.0, -30.0 * sun_H(0.0));   // blocker behind the target
  ASSERT_GT(model->evaluate<double>(0.0, w0).p_net_W, 100.0);  // charging
  BatterySpec battery;
  battery.capacity_J = 1e5;
  battery.initial_soc = 0.999;
  battery.safe_mode_soc = 0.3;
  const BatteryEnergy energy(model, layout_, battery, std::make_shared<std::optional<double>>());
  const TruthResult r = frozen_battery(energy, w0, 60.0, 1.0);
  ASSERT_EQ(r.status, SimStatus::kSuccess);
  // Beyond the capacity only by the integrator's error (rtol 1e-10 of 1e5 J).
  EXPECT_LE(r.coupled.col(0).maxCoeff() - battery.capacity_J, 1e-4);
  EXPECT_GT(r.coupled(r.coupled.rows() - 1, 0), 0.9999 * battery.capacity_J);  // and it charged
}

// The truth's thrust power is P_max |F| / F_max with |F| itself; the
// planner's smoothed norm (eps 1e-3 N) charged 0.1 W with the thruster off.
TEST_F(SunBlockingFixture, TheTruthBatteryPaysThrustPowerOnTheExactThrustNorm) {
  auto model = std::make_shared<SunBlockingModel>(layout_, chief_, params_);
  BatterySpec battery;
  battery.capacity_J = 1e5;
  battery.initial_soc = 0.5;
  battery.safe_mode_soc = 0.0;
  const BatteryEnergy energy(model, layout_, battery, std::make_shared<std::optional<double>>());
  const Eigen::VectorXd w0 = stage(0.0, -30.0 * sun_H(0.0));
  const auto q = model->evaluate<double>(0.0, w0);
  for (const double thrust_N : {0.0, 0.5}) {
    std::vector<Eigen::VectorXd> x = {w0.head(12), w0.segment(12, 12)};
    std::vector<Eigen::VectorXd> u = {Eigen::VectorXd::Zero(6), Eigen::VectorXd::Zero(6)};
    u[1](0) = thrust_N;  // the target's thrust (agent 1 in the fixture's layout)
    Eigen::VectorXd y = Eigen::VectorXd::Constant(1, 5e4), ydot(1);
    energy.rate(0.0, x, u, y, ydot);
    const double expected = q.p_gen_W - params_.bus_power_W -
                            params_.thrust_power_max_W * thrust_N / params_.target_thrust_max_N;
    EXPECT_NEAR(ydot(0), expected, 1e-6) << "|F| = " << thrust_N;
  }
}

TEST(FalconConfig, LinearSolverAndDynamicsCurvatureReachTheSettings) {
  const ConfigSpec c = load_config(std::nullopt, {});
  // The convex subproblems' linear solver and the dynamics' curvature reach
  // FALCON's settings; the certificate keeps MUMPS whatever the key says.
  EXPECT_EQ(falcon_settings(c.falcon).ipopt.linear_solver, LinearSolver::kLdl);
  EXPECT_FALSE(falcon_settings(c.falcon).dynamics_curvature);
  const ConfigSpec m =
      load_config(std::nullopt, {parse_override("falcon.ipopt_linear_solver=mumps", 1),
                                 parse_override("falcon.dynamics_curvature=true", 2)});
  EXPECT_EQ(falcon_settings(m.falcon).ipopt.linear_solver, LinearSolver::kMumps);
  EXPECT_TRUE(falcon_settings(m.falcon).dynamics_curvature);
  EXPECT_EQ(certificate_options(c.falcon).linear_solver, LinearSolver::kMumps);
}

}  // namespace
}  // namespace wolf
