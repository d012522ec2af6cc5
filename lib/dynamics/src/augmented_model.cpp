#include "wolf/dynamics/augmented_model.hpp"

#include <cmath>
#include <stdexcept>

namespace wolf {

AugmentedModel::AugmentedModel(std::unique_ptr<DynamicsModel> core,
                               std::vector<std::unique_ptr<AugmentedState>> augmented)
    : core_(std::move(core)), augmented_(std::move(augmented)) {
  state_layout_ = core_->state_layout();
  for (const auto& a : augmented_) state_layout_ = state_layout_.concatenated(a->layout());
}

void AugmentedModel::dynamics(double t, const VecRef& x, const VecRef& u, VecOut xdot) const {
  const int nc = core_->state_dim();
  core_->dynamics(t, x.head(nc), u, xdot.head(nc));
  int offset = nc;
  for (const auto& a : augmented_) {
    const int k = a->layout().size();
    a->rate(t, x, u, xdot.segment(offset, k));
    offset += k;
  }
}

void AugmentedModel::jacobians(double t, const VecRef& x, const VecRef& u, MatOut A,
                               MatOut B) const {
  const int nc = core_->state_dim();
  const int m = control_dim();
  A.setZero();
  core_->jacobians(t, x.head(nc), u, A.topLeftCorner(nc, nc), B.topRows(nc));
  int offset = nc;
  for (const auto& a : augmented_) {
    const int k = a->layout().size();
    a->rate_jacobians(t, x, u, A.middleRows(offset, k), B.block(offset, 0, k, m));
    offset += k;
  }
}

void AugmentedModel::event_functions(const VecRef& x, VecOut g) const {
  core_->event_functions(x.head(core_->state_dim()), g);
}

void AugmentedModel::apply_event(int index, VecOut x) const {
  core_->apply_event(index, x.head(core_->state_dim()));
}

ThrustImpulseState::ThrustImpulseState(int thrust_offset, double epsilon_N)
    : thrust_offset_(thrust_offset), epsilon_N_(epsilon_N), layout_({{"impulse_N_s", 1, "N s"}}) {
  if (!(epsilon_N > 0.0)) throw std::invalid_argument("smoothing epsilon must be positive");
}

void ThrustImpulseState::rate(double, const VecRef&, const VecRef& u, VecOut rate) const {
  const double f2 = u.segment<3>(thrust_offset_).squaredNorm();
  rate(0) = std::sqrt(f2 + epsilon_N_ * epsilon_N_) - epsilon_N_;
}

void ThrustImpulseState::rate_jacobians(double, const VecRef&, const VecRef& u, MatOut dx,
                                        MatOut du) const {
  const Eigen::Vector3d F = u.segment<3>(thrust_offset_);
  dx.setZero();
  du.setZero();
  du.block<1, 3>(0, thrust_offset_) =
      F.transpose() / std::sqrt(F.squaredNorm() + epsilon_N_ * epsilon_N_);
}

}  // namespace wolf
