#include "wolf/game/quadratic_cost.hpp"

#include <stdexcept>

namespace wolf {

QuadraticCost::QuadraticCost(const JointLayout& layout, int player, Eigen::MatrixXd Q,
                             Eigen::MatrixXd R, Eigen::MatrixXd Qf, Eigen::VectorXd x_ref)
    : nx_(layout.nx()),
      u_offset_(layout.w_u_offset(player)),
      m_(layout.m(player)),
      Q_(std::move(Q)),
      R_(std::move(R)),
      Qf_(std::move(Qf)),
      x_ref_(std::move(x_ref)) {
  if (Q_.rows() != nx_ || Q_.cols() != nx_ || Qf_.rows() != nx_ || Qf_.cols() != nx_ ||
      R_.rows() != m_ || R_.cols() != m_ || x_ref_.size() != nx_)
    throw std::invalid_argument("quadratic cost matrices have wrong sizes");
}

double QuadraticCost::stage_value(double, const VecRef& w) const {
  dx_ = w.head(nx_) - x_ref_;
  const auto u = w.segment(u_offset_, m_);
  Q_dx_.noalias() = Q_ * dx_;
  R_u_.noalias() = R_ * u;
  return 0.5 * dx_.dot(Q_dx_) + 0.5 * u.dot(R_u_);
}

void QuadraticCost::stage_gradient(double, const VecRef& w, VecOut g) const {
  g.setZero();
  dx_ = w.head(nx_) - x_ref_;
  g.head(nx_).noalias() = Q_ * dx_;
  g.segment(u_offset_, m_).noalias() = R_ * w.segment(u_offset_, m_);
}

void QuadraticCost::stage_hessian(double, const VecRef&, const std::vector<int>& indices,
                                  MatOut H) const {
  // The full Hessian is Q on the joint state and R on the player's control.
  const auto entry = [&](int a, int b) {
    if (a < nx_ && b < nx_) return Q_(a, b);
    const int ua = a - u_offset_, ub = b - u_offset_;
    if (ua >= 0 && ua < m_ && ub >= 0 && ub < m_) return R_(ua, ub);
    return 0.0;
  };
  for (std::size_t a = 0; a < indices.size(); ++a)
    for (std::size_t b = 0; b < indices.size(); ++b)
      H(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b)) = entry(indices[a], indices[b]);
}

double QuadraticCost::terminal_value(const VecRef& x) const {
  dx_ = x - x_ref_;
  Q_dx_.noalias() = Qf_ * dx_;
  return 0.5 * dx_.dot(Q_dx_);
}

void QuadraticCost::terminal_gradient(const VecRef& x, VecOut g) const {
  dx_ = x - x_ref_;
  g.noalias() = Qf_ * dx_;
}

void QuadraticCost::terminal_hessian(const VecRef&, MatOut H) const {
  H = Qf_;
}

}  // namespace wolf
