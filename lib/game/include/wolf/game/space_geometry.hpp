#pragma once
// Shared geometry of the space games, templated on the scalar type so that
// costs and constraints built on it are differentiated automatically.
//
// Frames: N inertial (Earth-centred), H the chief's Hill frame, B a body.
// A ground station is fixed on the rotating Earth (WGS84 geodetic site, the
// Earth turning about N's z axis at a constant rate from a given Greenwich
// sidereal angle at t = 0). The Sun is inertially fixed over a game.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <vector>

#include "wolf/dynamics/chief_orbit.hpp"
#include "wolf/dynamics/mrp.hpp"
#include "wolf/game/game.hpp"
#include "wolf/game/smooth.hpp"

namespace wolf {

template <class T>
using Vec3 = Eigen::Matrix<T, 3, 1>;

struct GroundStation {
  static constexpr double kEarthRate_rad_s = 7.2921150e-5;
  double latitude_rad = 0.0;
  double longitude_rad = 0.0;
  double altitude_m = 0.0;
  double gmst_at_epoch_rad = 0.0;
  Eigen::Vector3d position_N(double t_s) const;  // m
};

// Unit vector of right ascension / declination in N.
Eigen::Vector3d unit_from_ra_dec(double right_ascension_rad, double declination_rad);

// Whether the inertial point r_N is in the Earth's cylindrical shadow for an
// inertially fixed Sun direction s_N (unit, from the Earth toward the Sun).
bool in_earth_shadow(const Eigen::Vector3d& r_N, const Eigen::Vector3d& s_N);

// Body axis `axis_B` of a body with attitude sigma_BN, in H components:
// dcm_HN [BN]' a with [BN]' a = a + (8 s x (s x a) + 4 (1 - |s|^2) s x a) /
// (1 + |s|^2)^2 (the MRP direction cosine matrix, transposed, applied to a
// without forming it: two cross products instead of a 3 x 3 product, which
// matters for automatic derivatives).
template <class T>
Vec3<T> body_axis_H(const Eigen::Matrix3d& dcm_HN, const Vec3<T>& sigma_BN,
                    const Eigen::Vector3d& axis_B) {
  const Vec3<T> a = axis_B.cast<T>();
  const T s2 = sigma_BN.squaredNorm();
  const Vec3<T> sa = sigma_BN.cross(a);
  const Vec3<T> ssa = sigma_BN.cross(sa);
  const T denom = (1.0 + s2) * (1.0 + s2);
  const Vec3<T> axis_N = a + (8.0 * ssa + 4.0 * (1.0 - s2) * sa) / denom;
  return dcm_HN.cast<T>() * axis_N;
}

// Where a spacecraft player's blocks sit in the joint stage vector w.
struct SpacecraftStage {
  // Throws std::invalid_argument unless the player's state starts with a
  // spacecraft's (spacecraft_model.hpp).
  SpacecraftStage(const JointLayout& layout, int player);
  int r;       // r_DC_H_m
  int sigma;   // sigma_BN
  int thrust;  // thrust_H_N
};

// The stage indices of both players' positions and attitudes and of one
// thrust: what the space games' terms read.
std::vector<int> positions_attitudes_thrust(const SpacecraftStage& a, const SpacecraftStage& b,
                                            const SpacecraftStage& thrusting);

// beta with g(cos(Theta / 2)) = 1/2 for the full half-power beam width Theta;
// needs g_min < 1/2.
double gain_beta(double half_power_beamwidth_rad, double g_min);

}  // namespace wolf
