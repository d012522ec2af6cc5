#include "wolf/games/keep_out/constraint.hpp"

#include <cmath>
#include <stdexcept>

namespace wolf {

double keep_out_accumulator_eps(double depth_m, double relative_accel_m_s2) {
  if (!(depth_m > 0.0) || !(relative_accel_m_s2 > 0.0))
    throw std::invalid_argument("keep-out depth and relative acceleration must be positive");
  return 16.0 / 35.0 * std::sqrt(2.0 / relative_accel_m_s2) * std::pow(depth_m, 3.5);
}

double keep_out_hessian_bound(double min_separation_m) {
  if (!(min_separation_m > 0.0)) throw std::invalid_argument("separation bound must be positive");
  return 2.0 / min_separation_m;
}

KeepOutConstraint::KeepOutConstraint(const JointLayout& layout, int player_a, int position_offset_a,
                                     int player_b, int position_offset_b, int position_dim,
                                     double radius_m)
    : player_a_(player_a),
      player_b_(player_b),
      index_a_(layout.x_offset(player_a) + position_offset_a),
      index_b_(layout.x_offset(player_b) + position_offset_b),
      dim_(position_dim),
      radius_m_(radius_m) {
  if (player_a == player_b) throw std::invalid_argument("keep-out needs two distinct players");
  if (!(radius_m > 0.0)) throw std::invalid_argument("keep-out radius must be positive");
}

void KeepOutConstraint::value(double, const VecRef& w, VecOut c) const {
  c(0) = radius_m_ - (w.segment(index_a_, dim_) - w.segment(index_b_, dim_)).stableNorm();
}

void KeepOutConstraint::jacobian(double, const VecRef& w, MatOut J) const {
  Eigen::VectorXd& d = d_;
  d = w.segment(index_a_, dim_) - w.segment(index_b_, dim_);
  const double r = std::max(d.stableNorm(), 1e-12);
  J.setZero();
  J.block(0, index_a_, 1, dim_) = -d.transpose() / r;
  J.block(0, index_b_, 1, dim_) = d.transpose() / r;
}

}  // namespace wolf
