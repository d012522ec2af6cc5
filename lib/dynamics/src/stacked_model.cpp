#include "wolf/dynamics/stacked_model.hpp"

namespace wolf {

StackedModel::StackedModel(std::vector<std::unique_ptr<DynamicsModel>> parts)
    : parts_(std::move(parts)) {
  Offsets next{0, 0, 0};
  for (const auto& p : parts_) {
    offsets_.push_back(next);
    next.state += p->state_dim();
    next.control += p->control_dim();
    next.event += p->event_count();
    state_layout_ = state_layout_.concatenated(p->state_layout());
    control_layout_ = control_layout_.concatenated(p->control_layout());
  }
  event_count_ = next.event;
}

void StackedModel::dynamics(double t, const VecRef& x, const VecRef& u, VecOut xdot) const {
  for (std::size_t i = 0; i < parts_.size(); ++i) {
    const auto& p = *parts_[i];
    const Offsets& o = offsets_[i];
    p.dynamics(t, x.segment(o.state, p.state_dim()), u.segment(o.control, p.control_dim()),
               xdot.segment(o.state, p.state_dim()));
  }
}

void StackedModel::jacobians(double t, const VecRef& x, const VecRef& u, MatOut A, MatOut B) const {
  A.setZero();
  B.setZero();
  for (std::size_t i = 0; i < parts_.size(); ++i) {
    const auto& p = *parts_[i];
    const Offsets& o = offsets_[i];
    const int n = p.state_dim(), m = p.control_dim();
    p.jacobians(t, x.segment(o.state, n), u.segment(o.control, m), A.block(o.state, o.state, n, n),
                B.block(o.state, o.control, n, m));
  }
}

void StackedModel::weighted_hessian(double t, const VecRef& x, const VecRef& u, const VecRef& a,
                                    MatOut H) const {
  H.setZero();
  const int N = state_dim();
  part_hessians_.resize(parts_.size());
  for (std::size_t i = 0; i < parts_.size(); ++i) {
    const auto& p = *parts_[i];
    const Offsets& o = offsets_[i];
    const int n = p.state_dim(), m = p.control_dim();
    Eigen::MatrixXd& Hp = part_hessians_[i];
    Hp.resize(n + m, n + m);
    p.weighted_hessian(t, x.segment(o.state, n), u.segment(o.control, m), a.segment(o.state, n),
                       Hp);
    add_part_hessian(Hp, n, m, N, o.state, o.control, H);
  }
}

void StackedModel::event_functions(const VecRef& x, VecOut g) const {
  for (std::size_t i = 0; i < parts_.size(); ++i) {
    const auto& p = *parts_[i];
    if (p.event_count() == 0) continue;
    p.event_functions(x.segment(offsets_[i].state, p.state_dim()),
                      g.segment(offsets_[i].event, p.event_count()));
  }
}

void StackedModel::apply_event(int index, VecOut x) const {
  for (std::size_t i = 0; i < parts_.size(); ++i) {
    const auto& p = *parts_[i];
    const int local = index - offsets_[i].event;
    if (local >= 0 && local < p.event_count()) {
      p.apply_event(local, x.segment(offsets_[i].state, p.state_dim()));
      return;
    }
  }
}

}  // namespace wolf
