#include "wolf/tube/tube_model.hpp"

#include <Eigen/LU>
#include <stdexcept>

namespace wolf {

SlidingPairs spacecraft_pairs(double lambda_translation, double lambda_rotation) {
  SlidingPairs p;
  p.position = {0, 1, 2, 6, 7, 8};
  p.velocity = {3, 4, 5, 9, 10, 11};
  p.lambda.resize(6);
  p.lambda << Eigen::Vector3d::Constant(lambda_translation),
      Eigen::Vector3d::Constant(lambda_rotation);
  return p;
}

TubeModel::TubeModel(std::shared_ptr<const DynamicsModel> core, TubeParameters params,
                     const VectorLayout& phi_layout)
    : core_(std::move(core)), params_(std::move(params)) {
  const int p = static_cast<int>(params_.eta.size());
  if (phi_layout.size() != p || params_.disturbance_bound.size() != p ||
      params_.model_error_bound.size() != p)
    throw std::invalid_argument("tube parameters need one value per sliding pair");
  if (!(params_.alpha_min > 0.0 && params_.alpha_max >= params_.alpha_min && params_.v_max > 0.0))
    throw std::invalid_argument("tube needs 0 < alpha_min <= alpha_max and v_max > 0");
  state_layout_ = core_->state_layout()
                      .concatenated(phi_layout)
                      .concatenated(VectorLayout({{"alpha_tube_1_s", 1, "1/s"}}));
  control_layout_ =
      core_->control_layout().concatenated(VectorLayout({{"v_tube_1_s2", 1, "1/s^2"}}));
}

void TubeModel::dynamics(double t, const VecRef& x, const VecRef& u, VecOut xdot) const {
  const int n = core_->state_dim(), m = core_->control_dim(), p = pairs();
  core_->dynamics(t, x.head(n), u.head(m), xdot.head(n));
  const double alpha = x(alpha_offset());
  xdot.segment(n, p) = -alpha * x.segment(n, p) + params_.model_error_bound +
                       params_.disturbance_bound + params_.eta;
  xdot(alpha_offset()) = u(v_offset());
}

void TubeModel::jacobians(double t, const VecRef& x, const VecRef& u, MatOut A, MatOut B) const {
  const int n = core_->state_dim(), m = core_->control_dim(), p = pairs();
  A.setZero();
  B.setZero();
  core_->jacobians(t, x.head(n), u.head(m), A.topLeftCorner(n, n), B.topLeftCorner(n, m));
  const double alpha = x(alpha_offset());
  A.block(n, n, p, p).diagonal().setConstant(-alpha);
  A.block(n, alpha_offset(), p, 1) = -x.segment(n, p);
  B(alpha_offset(), v_offset()) = 1.0;
}

TubeBounds::TubeBounds(const DynamicsModel& core, SlidingPairs pairs, const VecRef& x_reference,
                       double coupling_margin, Eigen::VectorXd control_disturbance_bound)
    : n_(core.state_dim()),
      m_(core.control_dim()),
      pairs_(std::move(pairs)),
      control_disturbance_(std::move(control_disturbance_bound)) {
  const int p = pairs_.size();
  if (p != m_ || static_cast<int>(pairs_.velocity.size()) != p || pairs_.lambda.size() != p)
    throw std::invalid_argument("sliding control needs one pair per control");
  if (!(coupling_margin >= 1.0)) throw std::invalid_argument("coupling margin must be >= 1");
  if (control_disturbance_.size() != m_)
    throw std::invalid_argument("control disturbance bound needs one value per control");
  Eigen::MatrixXd A(n_, n_), B(n_, m_);
  core.jacobians(0.0, x_reference, Eigen::VectorXd::Zero(m_), A, B);
  auto block = [&](const std::vector<int>& rows, const std::vector<int>& cols) {
    Eigen::MatrixXd b(p, p);
    for (int i = 0; i < p; ++i)
      for (int j = 0; j < p; ++j) b(i, j) = std::abs(A(rows[i], cols[j]));
    return b;
  };
  const auto& pos = pairs_.position;
  const auto& vel = pairs_.velocity;
  K_p_ = coupling_margin * (pairs_.lambda.asDiagonal() * block(pos, pos) + block(vel, pos));
  K_v_ = coupling_margin * (pairs_.lambda.asDiagonal() * block(pos, vel) + block(vel, vel));
  Eigen::MatrixXd B_a(p, m_);
  for (int i = 0; i < p; ++i) B_a.row(i) = B.row(vel[i]);
  Eigen::FullPivLU<Eigen::MatrixXd> lu(B_a);
  if (!lu.isInvertible()) throw std::invalid_argument("acceleration control matrix is singular");
  B_inv_abs_ = lu.inverse().cwiseAbs();
}

void TubeBounds::correction(const VecRef& phi, double alpha, VecOut du) const {
  // g_p = Phi / alpha, g_v = 2 Phi.
  const Eigen::VectorXd c = alpha * phi + K_p_ * phi / alpha + 2.0 * K_v_ * phi;
  du = B_inv_abs_ * c;
}

void TubeBounds::correction_jacobian(const VecRef& phi, double alpha, MatOut J) const {
  const int p = pairs();
  Eigen::MatrixXd dc(p, p + 1);
  dc.leftCols(p) = K_p_ / alpha + 2.0 * K_v_;
  dc.leftCols(p).diagonal().array() += alpha;
  dc.col(p) = phi - K_p_ * phi / (alpha * alpha);
  J = B_inv_abs_ * dc;
}

void TubeBounds::deviation(const VecRef& phi, double alpha, VecOut gamma) const {
  gamma.setZero();
  for (int j = 0; j < pairs(); ++j) {
    gamma(pairs_.position[j]) = phi(j) / alpha;
    gamma(pairs_.velocity[j]) = 2.0 * phi(j);
  }
  correction(phi, alpha, gamma.tail(m_));
  gamma.tail(m_) += control_disturbance_;
}

void TubeBounds::deviation_jacobian(const VecRef& phi, double alpha, MatOut J) const {
  const int p = pairs();
  J.setZero();
  for (int j = 0; j < p; ++j) {
    J(pairs_.position[j], j) = 1.0 / alpha;
    J(pairs_.position[j], p) = -phi(j) / (alpha * alpha);
    J(pairs_.velocity[j], j) = 2.0;
  }
  correction_jacobian(phi, alpha, J.bottomRows(m_));
}

}  // namespace wolf
