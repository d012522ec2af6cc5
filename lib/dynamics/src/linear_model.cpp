#include "wolf/dynamics/linear_model.hpp"

#include <stdexcept>

namespace wolf {

LinearModel::LinearModel(Eigen::MatrixXd A, Eigen::MatrixXd B)
    : LinearModel(A, B, VectorLayout({{"x", static_cast<int>(A.rows()), "1"}}),
                  VectorLayout({{"u", static_cast<int>(B.cols()), "1"}})) {}

LinearModel::LinearModel(Eigen::MatrixXd A, Eigen::MatrixXd B, VectorLayout state_layout,
                         VectorLayout control_layout)
    : A_(std::move(A)),
      B_(std::move(B)),
      state_layout_(std::move(state_layout)),
      control_layout_(std::move(control_layout)) {
  if (A_.rows() != A_.cols() || A_.rows() == 0) throw std::invalid_argument("A must be square");
  if (B_.rows() != A_.rows() || B_.cols() == 0)
    throw std::invalid_argument("B must have as many rows as A and at least one column");
  if (state_layout_.size() != A_.rows() || control_layout_.size() != B_.cols())
    throw std::invalid_argument("layout sizes do not match A and B");
}

void LinearModel::dynamics(double, const VecRef& x, const VecRef& u, VecOut xdot) const {
  xdot.noalias() = A_ * x;
  xdot.noalias() += B_ * u;
}

void LinearModel::jacobians(double, const VecRef&, const VecRef&, MatOut A, MatOut B) const {
  A = A_;
  B = B_;
}

LinearModel make_double_integrator(int dim) {
  if (dim < 1 || dim > 3) throw std::invalid_argument("double integrator dimension must be 1..3");
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(2 * dim, 2 * dim);
  A.topRightCorner(dim, dim).setIdentity();
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(2 * dim, dim);
  B.bottomRows(dim).setIdentity();
  return LinearModel(A, B, double_integrator_state_layout(dim),
                     double_integrator_control_layout(dim));
}

VectorLayout double_integrator_state_layout(int dim) {
  return VectorLayout({{"position_m", dim, "m"}, {"velocity_m_s", dim, "m/s"}});
}

VectorLayout double_integrator_control_layout(int dim) {
  return VectorLayout({{"accel_m_s2", dim, "m/s^2"}});
}

}  // namespace wolf
