#pragma once
// Shared collision-avoidance (keep-out) constraint between two players:
//   c = r_min - |p_a - p_b| <= 0,
// with p_a, p_b 3-D (or lower-dimensional) position blocks of their states.
// Smooth wherever the players do not coincide.
#include "wolf/game/game.hpp"

namespace wolf {

// The accumulator bound eps (integral over a knot interval of
// max(0, c)^3, m^3 s) that keeps a keep-out dip between knots shallower than
// `depth_m`, for players whose relative acceleration is at most
// `relative_accel_m_s2` (the sum of their acceleration bounds): c = r - |d|
// has c'' <= |d''| <= a, so a dip of depth delta peaks with
// c(tau) >= delta - a tau^2 / 2, and its half on either side of the peak
// integrates to at least (16/35) sqrt(2 / a) delta^(7/2). The interval
// holding the peak holds one such half for dips narrower than an interval;
// the accumulator's quadrature (RK4 stage states) resolves depths down to a
// few centimetres on the crossing game (docs/method.md).
double keep_out_accumulator_eps(double depth_m, double relative_accel_m_s2);

// H_max of the keep-out c = r_min - |p_a - p_b| over the region where the
// separation stays above `min_separation_m` (> 0): the Hessian of -|d| in
// (p_a, p_b) has spectral norm 2 / |d|, at most 2 / min_separation_m.
double keep_out_hessian_bound(double min_separation_m);

class KeepOutConstraint final : public ConstraintFunction {
 public:
  // position_offset_*: offset of the position block inside each player's state.
  KeepOutConstraint(const JointLayout& layout, int player_a, int position_offset_a, int player_b,
                    int position_offset_b, int position_dim, double radius_m);
  int dim() const override { return 1; }
  void value(double t, const VecRef& w, VecOut c) const override;
  void jacobian(double t, const VecRef& w, MatOut J) const override;
  double radius_m() const { return radius_m_; }
  int player_a() const { return player_a_; }
  int player_b() const { return player_b_; }

 private:
  int player_a_, player_b_;
  int index_a_, index_b_, dim_;
  double radius_m_;
  mutable Eigen::VectorXd d_;  // jacobian's a - b, sized at the first call (no allocation after)
};

}  // namespace wolf
