#include "wolf/games/sun_blocking/model.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace wolf {

SunQuadrature solar_disk_quadrature(int rings) {
  if (rings < 0) throw std::invalid_argument("solar quadrature needs rings >= 0");
  // Annuli of equal radial width: a centre disk of radius b_1 and rings
  // [b_j, b_j+1], b_j = j / (rings + 1), each point weighted by its area share.
  SunQuadrature q;
  const double width = 1.0 / (rings + 1);
  q.points.emplace_back(0.0, 0.0);
  q.weights.push_back(width * width);
  for (int j = 1; j <= rings; ++j) {
    const double inner = j * width, outer = (j + 1) * width, mid = 0.5 * (inner + outer);
    const int count = 6 * j;
    for (int i = 0; i < count; ++i) {
      const double phi = 2.0 * std::numbers::pi * (i + 0.5 * (j % 2)) / count;
      q.points.emplace_back(mid * std::cos(phi), mid * std::sin(phi));
      q.weights.push_back((outer * outer - inner * inner) / count);
    }
  }
  return q;
}

SunBlockingModel::SunBlockingModel(const JointLayout& layout, ChiefOrbit chief,
                                   SunBlockingParameters params)
    : chief_(std::move(chief)),
      p_(params),
      quadrature_(solar_disk_quadrature(params.sun_rings)),
      B_(layout, params.blocker),
      T_(layout, params.target) {
  if (!(params.disk_radius_m > 0.0 && params.delta_R_m > 0.0 && params.delta_lambda_m > 0.0))
    throw std::invalid_argument("disk radius and smoothing widths must be positive");
  for (int iy = 0; iy < params.wing_points_y; ++iy)
    for (int iz = 0; iz < params.wing_points_z; ++iz)
      wing_points_.emplace_back(
          params.wing_inner_m + (iy + 0.5) * params.wing_length_m / params.wing_points_y,
          -0.5 * params.wing_width_m + (iz + 0.5) * params.wing_width_m / params.wing_points_z);
}

void SunBlockingModel::rays_H(double t, std::vector<Eigen::Vector3d>& rays) const {
  const Eigen::Vector3d s = chief_.at(t).dcm_HN * p_.sun_N;
  // e1, e2 span the plane perpendicular to s.
  const Eigen::Vector3d helper =
      std::abs(s.z()) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX();
  const Eigen::Vector3d e1 = s.cross(helper).normalized(), e2 = s.cross(e1);
  const double tr = std::tan(p_.sun_angular_radius_rad);
  rays.clear();
  for (const auto& xi : quadrature_.points)
    rays.push_back((s + tr * (xi.x() * e1 + xi.y() * e2)).normalized());
}

std::vector<int> SunBlockingModel::inputs() const {
  return positions_attitudes_thrust(B_, T_, T_);
}

}  // namespace wolf
