#include "wolf/game/space_geometry.hpp"

#include <stdexcept>

#include "wolf/dynamics/spacecraft_model.hpp"

namespace wolf {

Eigen::Vector3d GroundStation::position_N(double t_s) const {
  // WGS84 geodetic -> ECEF.
  constexpr double a = 6378137.0, f = 1.0 / 298.257223563;
  const double e2 = f * (2.0 - f);
  const double sl = std::sin(latitude_rad), cl = std::cos(latitude_rad);
  const double N = a / std::sqrt(1.0 - e2 * sl * sl);
  const Eigen::Vector3d r_ecef((N + altitude_m) * cl * std::cos(longitude_rad),
                               (N + altitude_m) * cl * std::sin(longitude_rad),
                               (N * (1.0 - e2) + altitude_m) * sl);
  const double theta = gmst_at_epoch_rad + kEarthRate_rad_s * t_s;
  return Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()) * r_ecef;
}

Eigen::Vector3d unit_from_ra_dec(double ra, double dec) {
  return Eigen::Vector3d(std::cos(dec) * std::cos(ra), std::cos(dec) * std::sin(ra), std::sin(dec));
}

bool in_earth_shadow(const Eigen::Vector3d& r_N, const Eigen::Vector3d& s_N) {
  constexpr double kEarthRadius_m = 6378137.0;
  const double along = r_N.dot(s_N);
  return along < 0.0 && (r_N - along * s_N).norm() < kEarthRadius_m;
}

double gain_beta(double beamwidth_rad, double g_min) {
  if (!(g_min >= 0.0 && g_min < 0.5)) throw std::invalid_argument("g_min must be in [0, 0.5)");
  if (!(beamwidth_rad > 0.0 && beamwidth_rad < 2.0 * M_PI))
    throw std::invalid_argument("beam width must be in (0, 2 pi)");
  return std::log((1.0 - g_min) / (0.5 - g_min)) / (1.0 - std::cos(beamwidth_rad / 2.0));
}

SpacecraftStage::SpacecraftStage(const JointLayout& layout, int player)
    : r(layout.x_offset(player) + spacecraft::kPosition),
      sigma(layout.x_offset(player) + spacecraft::kAttitude),
      thrust(layout.w_u_offset(player) + spacecraft::kThrust) {
  if (layout.n(player) < spacecraft::kStateDim || layout.m(player) < spacecraft::kControlDim)
    throw std::invalid_argument("a space game's players must be spacecraft");
}

std::vector<int> positions_attitudes_thrust(const SpacecraftStage& a, const SpacecraftStage& b,
                                            const SpacecraftStage& thrusting) {
  std::vector<int> inputs;
  for (const SpacecraftStage* s : {&a, &b})
    for (const int first : {s->r, s->sigma})
      for (int k = 0; k < 3; ++k) inputs.push_back(first + k);
  for (int k = 0; k < 3; ++k) inputs.push_back(thrusting.thrust + k);
  return inputs;
}

}  // namespace wolf
