#include "wolf/tube/tube_model.hpp"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <stdexcept>
#include <string>

#include "wolf/core/finite_difference.hpp"
#include "wolf/dynamics/spacecraft_model.hpp"
#include "wolf/game/smooth.hpp"

namespace wolf {
namespace {

// The smooth |u_b| = sqrt(|u_b|^2 + (kSmoothing max_b)^2) >= |u_b| of the
// disturbance bound: its curvature 1 / (kSmoothing max_b) at u = 0 stays
// within what a trust-region step of the controls resolves.
constexpr double kSmoothing = 0.05;
// Smoothing of |sigma*| and |omega*| in the attitude bound's rate (>= the
// magnitudes: the bound stays valid).
constexpr double kMagnitudeSmoothing = 1e-3;

}  // namespace

SlidingPairs spacecraft_pairs(double lambda_translation, double lambda_rotation) {
  SlidingPairs p;
  using namespace spacecraft;
  // Translation: r with v; attitude: sigma with omega.
  p.position = {kPosition, kPosition + 1, kPosition + 2, kAttitude, kAttitude + 1, kAttitude + 2};
  p.velocity = {kVelocity, kVelocity + 1, kVelocity + 2, kBodyRate, kBodyRate + 1, kBodyRate + 2};
  p.lambda.resize(6);
  p.lambda << Eigen::Vector3d::Constant(lambda_translation),
      Eigen::Vector3d::Constant(lambda_rotation);
  p.mrp_offset = kAttitude;
  return p;
}

std::vector<Eigen::VectorXd> spacecraft_reference_states(const VecRef& x0, double rate_bound,
                                                         double sigma_bound) {
  std::vector<Eigen::Vector3d> sigmas = {x0.segment<3>(spacecraft::kAttitude)};
  std::vector<Eigen::Vector3d> omegas = {x0.segment<3>(spacecraft::kBodyRate)};
  for (int i = 0; i < 3; ++i)
    for (const double sign : {1.0, -1.0}) {
      sigmas.push_back(sign * sigma_bound * Eigen::Vector3d::Unit(i));
      omegas.push_back(sign * rate_bound * Eigen::Vector3d::Unit(i));
    }
  std::vector<Eigen::VectorXd> states;
  for (const auto& sigma : sigmas)
    for (const auto& omega : omegas) {
      Eigen::VectorXd x = x0;
      x.segment<3>(spacecraft::kAttitude) = sigma;
      x.segment<3>(spacecraft::kBodyRate) = omega;
      states.push_back(x);
    }
  return states;
}

TubeModel::TubeModel(std::shared_ptr<const DynamicsModel> core,
                     std::shared_ptr<const TubeBounds> bounds, TubeParameters params,
                     const VectorLayout& phi_layout, const VectorLayout& bound_layout)
    : core_(std::move(core)), bounds_(std::move(bounds)), params_(std::move(params)) {
  const int p = static_cast<int>(params_.eta.size());
  if (phi_layout.size() != p || params_.model_error_bound.size() != p || bounds_->pairs() != p)
    throw std::invalid_argument("tube parameters need one value per sliding pair");
  if (bound_layout.size() != static_cast<int>(bounds_->kinematic_pairs().size()) +
                                 (bounds_->attitude_bound_index() >= 0 ? 1 : 0))
    throw std::invalid_argument(
        "tube needs one position bound per kinematic pair and one attitude bound per MRP block");
  if (!(params_.alpha_min > 0.0 && params_.alpha_max >= params_.alpha_min && params_.v_max > 0.0))
    throw std::invalid_argument("tube needs 0 < alpha_min <= alpha_max and v_max > 0");
  state_layout_ = core_->state_layout()
                      .concatenated(phi_layout)
                      .concatenated(bound_layout)
                      .concatenated(VectorLayout({{"alpha_tube_1_s", 1, "1/s"}}));
  control_layout_ =
      core_->control_layout().concatenated(VectorLayout({{"v_tube_1_s2", 1, "1/s^2"}}));
}

void TubeModel::dynamics(double t, const VecRef& x, const VecRef& u, VecOut xdot) const {
  const int n = core_->state_dim(), m = core_->control_dim(), p = pairs();
  const int nz = bounds_->tube_dim();
  core_->dynamics(t, x.head(n), u.head(m), xdot.head(n));
  const auto z = x.segment(n, nz);
  const double alpha = x(alpha_offset());
  TubeBounds::PairVector D(p);
  bounds_->disturbance(z, u.head(m), D);
  xdot.segment(n, p) = -alpha * z.head(p) + params_.model_error_bound + D + params_.eta;
  const std::vector<int>& kin = bounds_->kinematic_pairs();
  const Eigen::VectorXd& lambda = bounds_->sliding_pairs().lambda;
  for (std::size_t k = 0; k < kin.size(); ++k) {
    const int row = n + p + static_cast<int>(k);
    xdot(row) = -lambda(kin[k]) * x(row) + z(kin[k]);
  }
  if (const int g = bounds_->attitude_bound_index(); g >= 0)
    xdot(n + g) = bounds_->attitude_bound_rate(x.head(n), z);
  xdot(alpha_offset()) = u(v_offset());
}

void TubeModel::jacobians(double t, const VecRef& x, const VecRef& u, MatOut A, MatOut B) const {
  const int n = core_->state_dim(), m = core_->control_dim(), p = pairs();
  const int nz = bounds_->tube_dim();
  A.setZero();
  B.setZero();
  core_->jacobians(t, x.head(n), u.head(m), A.topLeftCorner(n, n), B.topLeftCorner(n, m));
  const double alpha = x(alpha_offset());
  TubeBounds::PairJacobian dD(p, nz + m);
  bounds_->disturbance_jacobian(x.segment(n, nz), u.head(m), dD);
  A.block(n, n, p, nz) = dD.leftCols(nz);
  A.block(n, n, p, p).diagonal().array() -= alpha;
  A.block(n, alpha_offset(), p, 1) -= x.segment(n, p);
  B.block(n, 0, p, m) = dD.rightCols(m);
  const std::vector<int>& kin = bounds_->kinematic_pairs();
  const Eigen::VectorXd& lambda = bounds_->sliding_pairs().lambda;
  for (std::size_t k = 0; k < kin.size(); ++k) {
    const int row = n + p + static_cast<int>(k);
    A(row, row) = -lambda(kin[k]);
    A(row, n + kin[k]) = 1.0;
  }
  if (const int g = bounds_->attitude_bound_index(); g >= 0)
    bounds_->attitude_bound_gradient(x.head(n), x.segment(n, nz), A.row(n + g).head(n),
                                     A.row(n + g).segment(n, nz));
  B(alpha_offset(), v_offset()) = 1.0;
}

void TubeModel::weighted_hessian(double t, const VecRef& x, const VecRef& u, const VecRef& a,
                                 MatOut H) const {
  const int n = core_->state_dim(), m = core_->control_dim(), p = pairs();
  const int nz = bounds_->tube_dim(), N = state_dim();
  H.setZero();
  Eigen::MatrixXd& H_core = ws_.H_core;
  H_core.resize(n + m, n + m);
  core_->weighted_hessian(t, x.head(n), u.head(m), a.head(n), H_core);
  add_part_hessian(H_core, n, m, N, 0, 0, H);
  const auto a_phi = a.segment(n, p);
  for (int j = 0; j < p; ++j) {  // d^2 (-a_j alpha Phi_j) / d alpha d Phi_j
    H(alpha_offset(), n + j) -= a_phi(j);
    H(n + j, alpha_offset()) -= a_phi(j);
  }
  // a_Phi' D(z, u*) in v = [z; u*]: z at n, u* at N in (x, u).
  {
    Eigen::VectorXd& v = ws_.v;
    v.resize(nz + m);
    v << x.segment(n, nz), u.head(m);
    TubeBounds::PairJacobian dD(p, nz + m);
    auto gradient = [&](const Eigen::VectorXd& w, Eigen::VectorXd& grad) {
      bounds_->disturbance_jacobian(w.head(nz), w.tail(m), dD);
      grad.noalias() = dD.transpose() * a_phi;
    };
    add_part_hessian(central_difference_jacobian(gradient, v, ws_.disturbance), nz, m, N, n, 0, H);
  }
  // a_Gamma Gamma'(x*, z): [x*; z] is the state's head.
  if (const int g = bounds_->attitude_bound_index(); g >= 0 && a(n + g) != 0.0) {
    auto gradient = [&](const Eigen::VectorXd& w, Eigen::VectorXd& grad) {
      grad.resize(n + nz);
      bounds_->attitude_bound_gradient(w.head(n), w.tail(nz), grad.head(n).transpose(),
                                       grad.tail(nz).transpose());
      grad *= a(n + g);
    };
    ws_.x = x.head(N);
    H.topLeftCorner(N, N) += central_difference_jacobian(gradient, ws_.x, ws_.attitude);
  }
}

TubeBounds::TubeBounds(const DynamicsModel& core, SlidingPairs pairs,
                       const std::vector<Eigen::VectorXd>& reference_states, double coupling_margin,
                       std::vector<NormBound> control_blocks, double disturbance_fraction)
    : n_(core.state_dim()),
      m_(core.control_dim()),
      pairs_(std::move(pairs)),
      blocks_(std::move(control_blocks)),
      block_of_(static_cast<std::size_t>(m_), -1),
      fraction_(disturbance_fraction) {
  const int p = pairs_.size();
  if (p != m_ || static_cast<int>(pairs_.velocity.size()) != p || pairs_.lambda.size() != p)
    throw std::invalid_argument("sliding control needs one pair per control");
  if (p > kMaxPairs)
    throw std::invalid_argument("a tube model supports at most " + std::to_string(kMaxPairs) +
                                " sliding pairs");
  if (!(coupling_margin >= 1.0)) throw std::invalid_argument("coupling margin must be >= 1");
  if (!(fraction_ >= 0.0 && fraction_ < 1.0))
    throw std::invalid_argument("disturbance fraction must be in [0, 1)");
  for (std::size_t b = 0; b < blocks_.size(); ++b) {
    const NormBound& block = blocks_[b];
    if (!(block.max > 0.0) || block.offset < 0 || block.offset + block.size > m_)
      throw std::invalid_argument("control block outside the controls");
    for (int k = block.offset; k < block.offset + block.size; ++k)
      block_of_[static_cast<std::size_t>(k)] = static_cast<int>(b);
  }
  for (int b : block_of_)
    if (b < 0) throw std::invalid_argument("every control needs a norm-bounded block");
  if (reference_states.empty()) throw std::invalid_argument("need a reference state");
  const auto& pos = pairs_.position;
  const auto& vel = pairs_.velocity;
  // Elementwise largest |df/dx| blocks over the reference states.
  Eigen::MatrixXd A(n_, n_), B(n_, m_);
  Eigen::MatrixXd PP = Eigen::MatrixXd::Zero(p, p), PV = PP, VP = PP, VV = PP;
  std::vector<bool> kinematic(static_cast<std::size_t>(p), true);
  for (const Eigen::VectorXd& x : reference_states) {
    core.jacobians(0.0, x, Eigen::VectorXd::Zero(m_), A, B);
    for (int i = 0; i < p; ++i) {
      Eigen::RowVectorXd unit = Eigen::RowVectorXd::Zero(n_);
      unit(vel[i]) = 1.0;
      if (A.row(pos[i]) != unit || !B.row(pos[i]).isZero(0.0))
        kinematic[static_cast<std::size_t>(i)] = false;
    }
    for (int i = 0; i < p; ++i)
      for (int j = 0; j < p; ++j) {
        PP(i, j) = std::max(PP(i, j), std::abs(A(pos[i], pos[j])));
        PV(i, j) = std::max(PV(i, j), std::abs(A(pos[i], vel[j])));
        VP(i, j) = std::max(VP(i, j), std::abs(A(vel[i], pos[j])));
        VV(i, j) = std::max(VV(i, j), std::abs(A(vel[i], vel[j])));
      }
  }
  bound_of_.assign(static_cast<std::size_t>(p), -1);
  for (int i = 0; i < p; ++i)
    if (kinematic[static_cast<std::size_t>(i)]) {
      bound_of_[static_cast<std::size_t>(i)] = p + static_cast<int>(kinematic_.size());
      kinematic_.push_back(i);
    }
  // The MRP pairs share the attitude bound Gamma (after the P's).
  const int mrp = pairs_.mrp_offset;
  for (int i = 0; i < p; ++i) {
    if (kinematic[static_cast<std::size_t>(i)]) continue;
    if (mrp < 0 || pos[i] < mrp || pos[i] >= mrp + 3)
      throw std::invalid_argument(
          "every sliding pair must be kinematic (position rate = velocity) or an MRP component");
    attitude_pairs_.push_back(i);
  }
  if (!attitude_pairs_.empty()) {
    if (attitude_pairs_.size() != 3)
      throw std::invalid_argument("the MRP block needs its three sliding pairs");
    for (int i : attitude_pairs_) {
      if (pairs_.lambda(i) != pairs_.lambda(attitude_pairs_[0]))
        throw std::invalid_argument("the MRP pairs need one sliding slope");
      bound_of_[static_cast<std::size_t>(i)] = p + static_cast<int>(kinematic_.size());
    }
    attitude_bound_ = p + static_cast<int>(kinematic_.size());
  }
  // c = alpha Phi + K_p g_p + K_v g_v (the header's lambda o |P_*| + |A_*|).
  const Eigen::MatrixXd K_p = coupling_margin * (pairs_.lambda.asDiagonal() * PP + VP);
  const Eigen::MatrixXd K_v = coupling_margin * (pairs_.lambda.asDiagonal() * PV + VV);
  Eigen::MatrixXd B_a(p, m_);
  for (int i = 0; i < p; ++i) B_a.row(i) = B.row(vel[i]);
  Eigen::FullPivLU<Eigen::MatrixXd> lu(B_a);
  if (!lu.isInvertible()) throw std::invalid_argument("acceleration control matrix is singular");
  B_inv_abs_ = lu.inverse().cwiseAbs();
  disturbance_gain_ = Eigen::MatrixXd::Zero(p, static_cast<Eigen::Index>(blocks_.size()));
  for (int k = 0; k < m_; ++k)
    disturbance_gain_.col(block_of_[static_cast<std::size_t>(k)]) +=
        fraction_ * B_a.col(k).cwiseAbs();
  {
    PairVector g_p, g_v;
    PairJacobian J_p, J_v;
    error_bounds(Eigen::VectorXd::Zero(tube_dim()), g_p, g_v, &J_p, &J_v);
    correction_jacobian_linear_ = B_inv_abs_ * (K_p * J_p + K_v * J_v);
  }
  for (const NormBound& block : blocks_) {
    Eigen::MatrixXd B_kb(static_cast<Eigen::Index>(kinematic_.size()), block.size);
    for (std::size_t k = 0; k < kinematic_.size(); ++k)
      B_kb.row(static_cast<Eigen::Index>(k)) =
          B_a.row(kinematic_[k]).segment(block.offset, block.size);
    if (B_kb.size() > 0)
      control_acceleration_ +=
          Eigen::JacobiSVD<Eigen::MatrixXd>(B_kb).singularValues()(0) * block.max;
  }
}

void TubeBounds::error_bounds(const VecRef& z, PairVector& g_p, PairVector& g_v, PairJacobian* J_p,
                              PairJacobian* J_v) const {
  const int p = pairs();
  g_p.resize(p);
  g_v.resize(p);
  if (J_p) J_p->setZero(p, tube_dim());
  if (J_v) J_v->setZero(p, tube_dim());
  for (int j = 0; j < p; ++j) {
    const int b = bound_of_[static_cast<std::size_t>(j)];
    const double lambda = pairs_.lambda(j);
    // |p~| <= P (or Gamma), |v~| = |s - lambda p~| <= Phi + lambda P.
    g_p(j) = z(b);
    g_v(j) = z(j) + lambda * z(b);
    if (J_p) (*J_p)(j, b) = 1.0;
    if (J_v) {
      (*J_v)(j, j) = 1.0;
      (*J_v)(j, b) = lambda;
    }
  }
}

// Gamma' = -(lambda / 4) (1 - r^2) Gamma + (1 / 4) (1 + r^2) S
//          + (1 / 4) (2 + 3 (2 a + Gamma)) w Gamma,   r = a + Gamma,
// with a >= |sigma*|, w >= |omega*| (smoothed magnitudes of the nominal's MRP
// and body rate) and S = |Phi_attitude|_2 >= |s_attitude|_2. The derivation
// (docs/method.md, "Attitude error bound"): e = sigma - sigma*,
// omega~ = s - lambda e, e' = (1/4) B(sigma) omega~ + (1/4) (B(sigma) -
// B(sigma*)) omega*; sym B(sigma) >= (1 - |sigma|^2) I, |B(sigma)| = 1 +
// |sigma|^2, |B(sigma) - B(sigma*)| <= (2 + 3 (|sigma| + |sigma*|)) |e| and
// |sigma| <= a + |e|, so d|e|/dt <= Gamma'(|e|) and |e| <= Gamma by the
// comparison lemma (Gamma = 0 where the plan starts, at the measured state).
TubeBounds::AttitudeTerms TubeBounds::attitude_terms(const VecRef& x_star, const VecRef& z) const {
  AttitudeTerms t;
  t.sigma = x_star.segment<3>(pairs_.mrp_offset);
  for (int c = 0; c < 3; ++c) {
    t.omega(c) = x_star(pairs_.velocity[attitude_pairs_[c]]);
    t.phi(c) = z(attitude_pairs_[c]);
  }
  t.lambda = pairs_.lambda(attitude_pairs_[0]);
  t.gamma = z(attitude_bound_);
  t.a = smooth_magnitude(t.sigma, kMagnitudeSmoothing);
  t.w = smooth_magnitude(t.omega, kMagnitudeSmoothing);
  t.S = t.phi.norm();
  t.r = t.a + t.gamma;
  return t;
}

double TubeBounds::attitude_bound_rate(const VecRef& x_star, const VecRef& z) const {
  const AttitudeTerms t = attitude_terms(x_star, z);
  return -0.25 * t.lambda * (1.0 - t.r * t.r) * t.gamma + 0.25 * (1.0 + t.r * t.r) * t.S +
         0.25 * (2.0 + 3.0 * (2.0 * t.a + t.gamma)) * t.w * t.gamma;
}

void TubeBounds::attitude_bound_gradient(const VecRef& x_star, const VecRef& z, RowOut d_x,
                                         RowOut d_z) const {
  const AttitudeTerms t = attitude_terms(x_star, z);
  const double lambda = t.lambda, gamma = t.gamma, a = t.a, w = t.w, S = t.S, r = t.r;
  const double dr = 0.5 * lambda * r * gamma + 0.5 * r * S;  // d rate / d r (r's part)
  const double d_a = dr + 1.5 * w * gamma;
  const double d_w = 0.25 * (2.0 + 3.0 * (2.0 * a + gamma)) * gamma;
  const double d_gamma = dr - 0.25 * lambda * (1.0 - r * r) +
                         0.25 * (2.0 + 3.0 * (2.0 * a + gamma)) * w + 0.75 * w * gamma;
  d_x.setZero();
  d_x.segment<3>(pairs_.mrp_offset) = d_a * t.sigma.transpose() / a;
  for (int c = 0; c < 3; ++c) d_x(pairs_.velocity[attitude_pairs_[c]]) = d_w * t.omega(c) / w;
  d_z.setZero();
  if (S > 0.0)
    for (int c = 0; c < 3; ++c) d_z(attitude_pairs_[c]) = 0.25 * (1.0 + r * r) * t.phi(c) / S;
  d_z(attitude_bound_) = d_gamma;
}

void TubeBounds::correction(const VecRef& z, VecOut du) const {
  // |B_a^-1| (alpha Phi + K_p g_p + K_v g_v) with g_p, g_v linear in z.
  du.noalias() = correction_jacobian_linear_ * z;
  du.noalias() += z(tube_dim() - 1) * (B_inv_abs_ * z.head(pairs()));
}

void TubeBounds::correction_jacobian(const VecRef& z, MatOut J) const {
  const int p = pairs(), a = tube_dim() - 1;
  // d/dz of |B_a^-1| (alpha Phi + K_p g_p + K_v g_v), alpha = z(a), Phi = z.head(p).
  J = correction_jacobian_linear_;
  J.leftCols(p) += z(a) * B_inv_abs_;
  J.col(a).noalias() += B_inv_abs_ * z.head(p);
}

void TubeBounds::applied_norms(const VecRef& du, const PairJacobian* ddu, const VecRef& u_star,
                               PairVector& a, PairJacobian* J) const {
  const int nz = tube_dim();
  if (J) J->setZero(static_cast<Eigen::Index>(blocks_.size()), nz + m_);
  a.resize(static_cast<Eigen::Index>(blocks_.size()));
  for (std::size_t b = 0; b < blocks_.size(); ++b) {
    const NormBound& block = blocks_[b];
    const auto row = static_cast<Eigen::Index>(b);
    const double eps = kSmoothing * block.max;
    const PairVector u = u_star.segment(block.offset, block.size);
    const auto du_b = du.segment(block.offset, block.size);
    const double u_norm = smooth_magnitude(u, eps), du_norm = du_b.norm();
    a(row) = u_norm + du_norm;
    if (!J) continue;
    J->block(row, nz + block.offset, 1, block.size) = u.transpose() / u_norm;
    // Coefficient-wise products: these are a few entries wide, below where
    // a blocked product pays.
    if (du_norm > 0.0) {
      const Eigen::Matrix<double, 1, Eigen::Dynamic, Eigen::RowMajor, 1, kMaxPairs> unit =
          du_b.transpose() / du_norm;
      J->block(row, 0, 1, nz) = unit.lazyProduct(ddu->middleRows(block.offset, block.size));
    }
  }
}

void TubeBounds::disturbance(const VecRef& z, const VecRef& u_star, VecOut D) const {
  PairVector du(m_), a;
  correction(z, du);
  applied_norms(du, nullptr, u_star, a, nullptr);
  D.noalias() = disturbance_gain_ * a;
}

void TubeBounds::disturbance_jacobian(const VecRef& z, const VecRef& u_star, MatOut J) const {
  PairVector du(m_), a;
  PairJacobian ddu(m_, tube_dim()), Ja;
  correction(z, du);
  correction_jacobian(z, ddu);
  applied_norms(du, &ddu, u_star, a, &Ja);
  J.noalias() = disturbance_gain_.lazyProduct(Ja);
}

void TubeBounds::deviation(const VecRef& z, const VecRef& u_star, VecOut gamma) const {
  PairVector g_p, g_v;
  error_bounds(z, g_p, g_v, nullptr, nullptr);
  gamma.setZero();
  for (int j = 0; j < pairs(); ++j) {
    gamma(pairs_.position[j]) = g_p(j);
    gamma(pairs_.velocity[j]) = g_v(j);
  }
  correction(z, gamma.tail(m_));
  PairVector a;
  applied_norms(gamma.tail(m_), nullptr, u_star, a, nullptr);
  for (int k = 0; k < m_; ++k) gamma(n_ + k) += fraction_ * a(block_of_[k]);
}

void TubeBounds::deviation_jacobian(const VecRef& z, const VecRef& u_star, MatOut J) const {
  const int nz = tube_dim();
  PairVector g_p, g_v;
  PairJacobian J_p, J_v;
  error_bounds(z, g_p, g_v, &J_p, &J_v);
  J.setZero();
  for (int j = 0; j < pairs(); ++j) {
    J.block(pairs_.position[j], 0, 1, nz) = J_p.row(j);
    J.block(pairs_.velocity[j], 0, 1, nz) = J_v.row(j);
  }
  PairVector du(m_), a;
  PairJacobian ddu(m_, nz), Ja;
  correction(z, du);
  correction_jacobian(z, ddu);
  J.block(n_, 0, m_, nz) = ddu;
  applied_norms(du, &ddu, u_star, a, &Ja);
  for (int k = 0; k < m_; ++k) J.row(n_ + k) += fraction_ * Ja.row(block_of_[k]);
}

}  // namespace wolf
