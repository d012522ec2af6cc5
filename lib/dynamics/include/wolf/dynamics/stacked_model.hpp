#pragma once
// Block-diagonal stack of independent sub-models sharing time: the state and
// control are the concatenations of the parts', and each part's derivative
// depends only on its own blocks. A spacecraft is the stack of its
// translational and attitude models.
#include <memory>
#include <vector>

#include "wolf/dynamics/model.hpp"

namespace wolf {

class StackedModel final : public DynamicsModel {
 public:
  explicit StackedModel(std::vector<std::unique_ptr<DynamicsModel>> parts);

  const VectorLayout& state_layout() const override { return state_layout_; }
  const VectorLayout& control_layout() const override { return control_layout_; }
  void dynamics(double t, const VecRef& x, const VecRef& u, VecOut xdot) const override;
  void jacobians(double t, const VecRef& x, const VecRef& u, MatOut A, MatOut B) const override;
  // Block diagonal: each part's own Hessian in its own states and controls.
  void weighted_hessian(double t, const VecRef& x, const VecRef& u, const VecRef& a,
                        MatOut H) const override;

  int event_count() const override { return event_count_; }
  void event_functions(const VecRef& x, VecOut g) const override;
  void apply_event(int index, VecOut x) const override;

  const DynamicsModel& part(int i) const { return *parts_[i]; }
  int part_count() const { return static_cast<int>(parts_.size()); }

 private:
  struct Offsets {
    int state, control, event;
  };
  std::vector<std::unique_ptr<DynamicsModel>> parts_;
  std::vector<Offsets> offsets_;
  VectorLayout state_layout_;
  VectorLayout control_layout_;
  int event_count_ = 0;
  mutable std::vector<Eigen::MatrixXd> part_hessians_;  // weighted_hessian's, per part
};

}  // namespace wolf
