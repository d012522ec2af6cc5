#include "wolf/dynamics/chief_orbit.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace wolf {
namespace {

Eigen::Matrix3d rot3(double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  Eigen::Matrix3d R;
  R << c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0;
  return R;
}

Eigen::Matrix3d rot1(double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  Eigen::Matrix3d R;
  R << 1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c;
  return R;
}

// Solves Kepler's equation M = E - e sin E by Newton's method.
double eccentric_anomaly(double mean_anomaly, double e) {
  double E = e < 0.8 ? mean_anomaly : std::numbers::pi;
  for (int i = 0; i < 50; ++i) {
    const double step = (E - e * std::sin(E) - mean_anomaly) / (1.0 - e * std::cos(E));
    E -= step;
    if (std::abs(step) < 1e-15) break;
  }
  return E;
}

}  // namespace

ChiefOrbit::ChiefOrbit(const KeplerElements& el) : elements_(el) {
  if (!(el.mu_m3_s2 > 0.0)) throw std::invalid_argument("mu must be positive");
  if (!(el.semi_major_axis_m > 0.0))
    throw std::invalid_argument("semi-major axis must be positive");
  if (!(el.eccentricity >= 0.0 && el.eccentricity < 1.0))
    throw std::invalid_argument("eccentricity must be in [0, 1)");
  const double e = el.eccentricity;
  mean_motion_ = std::sqrt(el.mu_m3_s2 / std::pow(el.semi_major_axis_m, 3));
  semi_latus_rectum_ = el.semi_major_axis_m * (1.0 - e * e);
  const double E0 = 2.0 * std::atan2(std::sqrt(1.0 - e) * std::sin(el.true_anomaly_rad / 2.0),
                                     std::sqrt(1.0 + e) * std::cos(el.true_anomaly_rad / 2.0));
  mean_anomaly_at_epoch_ = E0 - e * std::sin(E0);
  dcm_NP_ = rot3(el.raan_rad) * rot1(el.inclination_rad) * rot3(el.arg_periapsis_rad);
}

double ChiefOrbit::period_s() const {
  return 2.0 * std::numbers::pi / mean_motion_;
}

ChiefState ChiefOrbit::at(double t_s) const {
  const double e = elements_.eccentricity;
  const double mu = elements_.mu_m3_s2;
  const double E = eccentric_anomaly(mean_anomaly_at_epoch_ + mean_motion_ * t_s, e);
  const double nu = 2.0 * std::atan2(std::sqrt(1.0 + e) * std::sin(E / 2.0),
                                     std::sqrt(1.0 - e) * std::cos(E / 2.0));
  const double p = semi_latus_rectum_;
  const double h = std::sqrt(mu * p);

  ChiefState s;
  s.radius_m = p / (1.0 + e * std::cos(nu));
  s.radius_rate_m_s = std::sqrt(mu / p) * e * std::sin(nu);
  s.theta_dot_rad_s = h / (s.radius_m * s.radius_m);
  s.theta_ddot_rad_s2 = -2.0 * s.radius_rate_m_s * s.theta_dot_rad_s / s.radius_m;

  const Eigen::Vector3d r_P(s.radius_m * std::cos(nu), s.radius_m * std::sin(nu), 0.0);
  const Eigen::Vector3d v_P(-std::sqrt(mu / p) * std::sin(nu),
                            std::sqrt(mu / p) * (e + std::cos(nu)), 0.0);
  s.r_CN_N = dcm_NP_ * r_P;
  s.v_CN_N = dcm_NP_ * v_P;
  const Eigen::Vector3d o_r = s.r_CN_N.normalized();
  const Eigen::Vector3d o_h = s.r_CN_N.cross(s.v_CN_N).normalized();
  const Eigen::Vector3d o_t = o_h.cross(o_r);
  s.dcm_HN.row(0) = o_r.transpose();
  s.dcm_HN.row(1) = o_t.transpose();
  s.dcm_HN.row(2) = o_h.transpose();
  return s;
}

void hill_to_inertial(const ChiefState& chief, const Eigen::Vector3d& r_DC_H,
                      const Eigen::Vector3d& v_DC_H, Eigen::Vector3d& r_DN_N,
                      Eigen::Vector3d& v_DN_N) {
  const Eigen::Vector3d omega_HN_H(0.0, 0.0, chief.theta_dot_rad_s);
  const Eigen::Matrix3d dcm_NH = chief.dcm_HN.transpose();
  r_DN_N = chief.r_CN_N + dcm_NH * r_DC_H;
  v_DN_N = chief.v_CN_N + dcm_NH * (v_DC_H + omega_HN_H.cross(r_DC_H));
}

void inertial_to_hill(const ChiefState& chief, const Eigen::Vector3d& r_DN_N,
                      const Eigen::Vector3d& v_DN_N, Eigen::Vector3d& r_DC_H,
                      Eigen::Vector3d& v_DC_H) {
  const Eigen::Vector3d omega_HN_H(0.0, 0.0, chief.theta_dot_rad_s);
  r_DC_H = chief.dcm_HN * (r_DN_N - chief.r_CN_N);
  v_DC_H = chief.dcm_HN * (v_DN_N - chief.v_CN_N) - omega_HN_H.cross(r_DC_H);
}

}  // namespace wolf
