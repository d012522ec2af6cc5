#include "wolf/tube/robust_constraints.hpp"

#include <cmath>
#include <stdexcept>

#include "wolf/game/smooth.hpp"

namespace wolf {
namespace {

// The smoothed magnitudes S_j = sqrt(g_j^2 + (kappa h_j gamma_j)^2) >= |g_j|
// of a row's gradient.
void smoothed_magnitude(const Eigen::Ref<const Eigen::RowVectorXd, 0, Eigen::InnerStride<>>& g,
                        const Eigen::VectorXd& h, const Eigen::VectorXd& gamma, double kappa,
                        Eigen::RowVectorXd& S) {
  S = (g.array().square() + (kappa * h).cwiseProduct(gamma).transpose().array().square()).sqrt();
}

}  // namespace

TightenedConstraint::TightenedConstraint(std::shared_ptr<const ConstraintFunction> inner,
                                         std::vector<PlayerTube> tubes,
                                         Eigen::VectorXd hessian_diagonal,
                                         double gradient_smoothing, double margin)
    : inner_(std::move(inner)),
      tubes_(std::move(tubes)),
      hessian_diagonal_(std::move(hessian_diagonal)),
      smoothing_(gradient_smoothing),
      margin_(margin) {
  if (!(margin_ >= 0.0)) throw std::invalid_argument("tightening margin must be >= 0");
  if (!(hessian_diagonal_.array() >= 0.0).all())
    throw std::invalid_argument("Hessian bounds must be >= 0");
  if (!(smoothing_ >= 0.0 && smoothing_ <= 1.0))
    throw std::invalid_argument("gradient smoothing must be in [0, 1]");
}

void TightenedConstraint::deviation(const VecRef& w, Eigen::VectorXd& gamma,
                                    std::vector<Eigen::MatrixXd>* dgamma) const {
  gamma.setZero(w.size());
  if (dgamma) dgamma->resize(tubes_.size());
  for (std::size_t t = 0; t < tubes_.size(); ++t) {
    const PlayerTube& p = tubes_[t];
    const TubeBounds& b = *p.bounds;
    const int n = b.state_dim(), m = b.control_dim(), nz = b.tube_dim();
    const auto z = w.segment(p.tube_offset, nz);
    const auto u_star = w.segment(p.u_offset, m);
    Eigen::VectorXd& g = ws_.deviation;
    g.resize(n + m);
    b.deviation(z, u_star, g);
    gamma.segment(p.x_offset, n) = g.head(n);
    gamma.segment(p.u_offset, m) = g.tail(m);
    if (!dgamma) continue;
    (*dgamma)[t].resize(n + m, nz + m);
    b.deviation_jacobian(z, u_star, (*dgamma)[t]);
  }
}

void TightenedConstraint::add_through_deviation(const Eigen::RowVectorXd& v,
                                                const std::vector<Eigen::MatrixXd>& dgamma,
                                                Eigen::Ref<Eigen::RowVectorXd> out) const {
  for (std::size_t t = 0; t < tubes_.size(); ++t) {
    const PlayerTube& p = tubes_[t];
    const int n = p.bounds->state_dim(), m = p.bounds->control_dim(), nz = p.bounds->tube_dim();
    const Eigen::MatrixXd& dg = dgamma[t];
    const auto v_x = v.segment(p.x_offset, n), v_u = v.segment(p.u_offset, m);
    out.segment(p.tube_offset, nz).noalias() += v_x * dg.topLeftCorner(n, nz);
    out.segment(p.tube_offset, nz).noalias() += v_u * dg.bottomLeftCorner(m, nz);
    out.segment(p.u_offset, m).noalias() += v_x * dg.topRightCorner(n, m);
    out.segment(p.u_offset, m).noalias() += v_u * dg.bottomRightCorner(m, m);
  }
}

void TightenedConstraint::value(double t, const VecRef& w, VecOut c) const {
  evaluate(t, w, &c, nullptr);
}

void TightenedConstraint::jacobian(double t, const VecRef& w, MatOut J) const {
  evaluate(t, w, nullptr, &J);
}

void TightenedConstraint::value_and_jacobian(double t, const VecRef& w, VecOut c, MatOut J) const {
  evaluate(t, w, &c, &J);
}

void TightenedConstraint::evaluate(double t, const VecRef& w, VecOut* c, MatOut* J) const {
  const int d = dim();
  const Eigen::Index nw = w.size();
  Eigen::MatrixXd& J_inner = ws_.J_inner;
  Eigen::VectorXd& gamma = ws_.gamma;
  Eigen::RowVectorXd& S = ws_.S;
  J_inner.resize(d, nw);
  inner_->jacobian(t, w, J_inner);
  deviation(w, gamma, J ? &ws_.dgamma : nullptr);
  if (c) inner_->value(t, w, *c);
  const double half_h_gamma_sq = 0.5 * hessian_diagonal_.dot(gamma.cwiseAbs2());
  if (J) {
    ws_.J_plus.resize(d, nw);
    ws_.J_minus.resize(d, nw);
    ws_.h_gamma_sq = (smoothing_ * hessian_diagonal_).cwiseProduct(gamma).cwiseAbs2();
    ws_.h_gamma = hessian_diagonal_.cwiseProduct(gamma).transpose();
  }
  for (int r = 0; r < d; ++r) {
    smoothed_magnitude(J_inner.row(r), hessian_diagonal_, gamma, smoothing_, S);
    if (c) (*c)(r) += S.dot(gamma) + half_h_gamma_sq + margin_;
    if (!J) continue;
    // d S_j / d g_j = g_j / S_j and d (S_j gamma_j) / d gamma_j = S_j + (h_j
    // gamma_j)^2 / S_j; both vanish with S_j.
    ws_.inv_S = (S.array() > 0.0).select(S.cwiseInverse(), 0.0);
    ws_.direction = J_inner.row(r).cwiseProduct(ws_.inv_S).transpose().cwiseProduct(gamma);
    auto row = J->row(r);
    row = J_inner.row(r);
    const double size = ws_.direction.lpNorm<Eigen::Infinity>();
    if (size > 0.0) {
      // Central difference of grad c_r along the direction; the step moves w
      // by ~1e-6 of its scale.
      const double h = 1e-6 * std::max(1.0, w.lpNorm<Eigen::Infinity>()) / size;
      ws_.shifted = w + h * ws_.direction;
      inner_->jacobian(t, ws_.shifted, ws_.J_plus);
      ws_.shifted = w - h * ws_.direction;
      inner_->jacobian(t, ws_.shifted, ws_.J_minus);
      row += (ws_.J_plus.row(r) - ws_.J_minus.row(r)) / (2.0 * h);
    }
    ws_.through = S + ws_.h_gamma_sq.cwiseProduct(ws_.inv_S) + ws_.h_gamma;
    ws_.added.setZero(nw);
    add_through_deviation(ws_.through, ws_.dgamma, ws_.added);
    row += ws_.added;
  }
}

AncillaryAuthority::AncillaryAuthority(PlayerTube tube, std::vector<NormBound> control_bounds,
                                       double disturbance_fraction)
    : tube_(std::move(tube)), bounds_(std::move(control_bounds)), fraction_(disturbance_fraction) {
  if (!(fraction_ >= 0.0 && fraction_ < 1.0))
    throw std::invalid_argument("disturbance fraction must be in [0, 1)");
  for (const NormBound& b : bounds_)
    if (!(b.max > 0.0) || b.offset + b.size > tube_.bounds->control_dim())
      throw std::invalid_argument("authority bound outside the player's controls");
}

void AncillaryAuthority::value(double, const VecRef& w, VecOut c) const {
  const TubeBounds& tb = *tube_.bounds;
  Eigen::VectorXd &du = ws_.du, &u = ws_.u;
  du.resize(tb.control_dim());
  tb.correction(w.segment(tube_.tube_offset, tb.tube_dim()), du);
  for (std::size_t r = 0; r < bounds_.size(); ++r) {
    const NormBound& b = bounds_[r];
    const double eps = 1e-3 * b.max;
    u = w.segment(tube_.u_offset + b.offset, b.size);
    c(static_cast<Eigen::Index>(r)) =
        (1.0 + fraction_) * (smooth_magnitude(u, eps) + du.segment(b.offset, b.size).norm()) -
        b.max;
  }
}

void AncillaryAuthority::jacobian(double, const VecRef& w, MatOut J) const {
  const TubeBounds& tb = *tube_.bounds;
  const int nz = tb.tube_dim();
  Eigen::VectorXd &z = ws_.z, &du = ws_.du, &u = ws_.u, &du_b = ws_.du_b;
  Eigen::MatrixXd& ddu = ws_.ddu;
  z = w.segment(tube_.tube_offset, nz);
  du.resize(tb.control_dim());
  ddu.resize(tb.control_dim(), nz);
  tb.correction(z, du);
  tb.correction_jacobian(z, ddu);
  J.setZero();
  for (std::size_t r = 0; r < bounds_.size(); ++r) {
    const NormBound& b = bounds_[r];
    const auto row = static_cast<Eigen::Index>(r);
    const double eps = 1e-3 * b.max;
    u = w.segment(tube_.u_offset + b.offset, b.size);
    J.block(row, tube_.u_offset + b.offset, 1, b.size) =
        (1.0 + fraction_) * u.transpose() / smooth_magnitude(u, eps);
    du_b = du.segment(b.offset, b.size);
    const double norm = du_b.norm();
    if (norm == 0.0) continue;
    ws_.d_norm.noalias() = du_b.transpose() * ddu.middleRows(b.offset, b.size);
    ws_.d_norm /= norm;
    J.block(row, tube_.tube_offset, 1, nz) = (1.0 + fraction_) * ws_.d_norm;
  }
}

}  // namespace wolf
