#pragma once
// Independent reference for relative motion: exact Keplerian propagation of
// an inertial state with Lagrange's f and g functions in the eccentric
// anomaly difference (Battin, ch. 4), and the Hill-frame map written out
// from its definition.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

namespace wolf::test {

struct InertialState {
  Eigen::Vector3d r, v;
};

inline InertialState kepler_propagate(double mu, const InertialState& s0, double dt) {
  const double r0 = s0.r.norm();
  const double a = 1.0 / (2.0 / r0 - s0.v.squaredNorm() / mu);
  const double sigma0 = s0.r.dot(s0.v) / std::sqrt(mu);
  const double n = std::sqrt(mu / (a * a * a));
  // n dt = dE - (1 - r0/a) sin dE + sigma0 / sqrt(a) (1 - cos dE)
  double dE = n * dt;
  for (int i = 0; i < 100; ++i) {
    const double F =
        dE - (1.0 - r0 / a) * std::sin(dE) + sigma0 / std::sqrt(a) * (1.0 - std::cos(dE)) - n * dt;
    const double dF = 1.0 - (1.0 - r0 / a) * std::cos(dE) + sigma0 / std::sqrt(a) * std::sin(dE);
    dE -= F / dF;
    if (std::abs(F) < 1e-15) break;
  }
  const double r = a + (r0 - a) * std::cos(dE) + sigma0 * std::sqrt(a) * std::sin(dE);
  const double f = 1.0 - a / r0 * (1.0 - std::cos(dE));
  const double g =
      a * sigma0 / std::sqrt(mu) * (1.0 - std::cos(dE)) + r0 * std::sqrt(a / mu) * std::sin(dE);
  const double fdot = -std::sqrt(mu * a) / (r * r0) * std::sin(dE);
  const double gdot = 1.0 - a / r * (1.0 - std::cos(dE));
  return {f * s0.r + g * s0.v, fdot * s0.r + gdot * s0.v};
}

// Relative position and rotating-frame velocity of `deputy` in the Hill frame of `chief`.
inline InertialState hill_relative(const InertialState& chief, const InertialState& deputy) {
  const Eigen::Vector3d h = chief.r.cross(chief.v);
  const Eigen::Vector3d ex = chief.r.normalized(), ez = h.normalized(), ey = ez.cross(ex);
  Eigen::Matrix3d HN;
  HN << ex.transpose(), ey.transpose(), ez.transpose();
  const Eigen::Vector3d omega_N = h / chief.r.squaredNorm();  // Hill frame rate
  const Eigen::Vector3d dr = deputy.r - chief.r, dv = deputy.v - chief.v;
  return {HN * dr, HN * (dv - omega_N.cross(dr))};
}

// Inverse of hill_relative: the deputy's inertial state.
inline InertialState from_hill(const InertialState& chief, const InertialState& rel_H) {
  const Eigen::Vector3d h = chief.r.cross(chief.v);
  const Eigen::Vector3d ex = chief.r.normalized(), ez = h.normalized(), ey = ez.cross(ex);
  Eigen::Matrix3d NH;
  NH << ex, ey, ez;
  const Eigen::Vector3d omega_N = h / chief.r.squaredNorm();
  const Eigen::Vector3d dr = NH * rel_H.r;
  return {chief.r + dr, chief.v + NH * rel_H.v + omega_N.cross(dr)};
}

}  // namespace wolf::test
