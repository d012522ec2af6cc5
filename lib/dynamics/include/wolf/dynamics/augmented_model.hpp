#pragma once
// A core model extended by augmented states (integrals of functions of the
// agent's state and control), e.g. delivered impulse, and later detection
// intensity, battery energy, tube states and the accumulators of
// continuous-time constraints. The core model is not touched: each augmented
// block computes its rate from the full agent state and control.
#include <memory>
#include <vector>

#include "wolf/dynamics/model.hpp"

namespace wolf {

class AugmentedState {
 public:
  virtual ~AugmentedState() = default;
  virtual const VectorLayout& layout() const = 0;
  // rate = d/dt of this block; x is the full augmented agent state.
  virtual void rate(double t, const VecRef& x, const VecRef& u, VecOut rate) const = 0;
  // d rate / dx (k x n_full) and d rate / du (k x m), assigned completely.
  virtual void rate_jacobians(double t, const VecRef& x, const VecRef& u, MatOut dx,
                              MatOut du) const = 0;
};

class AugmentedModel final : public DynamicsModel {
 public:
  AugmentedModel(std::unique_ptr<DynamicsModel> core,
                 std::vector<std::unique_ptr<AugmentedState>> augmented);

  const VectorLayout& state_layout() const override { return state_layout_; }
  const VectorLayout& control_layout() const override { return core_->control_layout(); }
  void dynamics(double t, const VecRef& x, const VecRef& u, VecOut xdot) const override;
  void jacobians(double t, const VecRef& x, const VecRef& u, MatOut A, MatOut B) const override;

  int event_count() const override { return core_->event_count(); }
  void event_functions(const VecRef& x, VecOut g) const override;
  void apply_event(int index, VecOut x) const override;

  const DynamicsModel& core() const { return *core_; }

 private:
  std::unique_ptr<DynamicsModel> core_;
  std::vector<std::unique_ptr<AugmentedState>> augmented_;
  VectorLayout state_layout_;
};

// Delivered thrust impulse I' = sqrt(|F|^2 + eps^2) - eps  [N s]: the smooth
// thrust magnitude that also drives the paper's thruster-detection rate.
class ThrustImpulseState final : public AugmentedState {
 public:
  // `thrust_offset`: index of the 3-vector thrust in the control vector.
  ThrustImpulseState(int thrust_offset, double epsilon_N);
  const VectorLayout& layout() const override { return layout_; }
  void rate(double t, const VecRef& x, const VecRef& u, VecOut rate) const override;
  void rate_jacobians(double t, const VecRef& x, const VecRef& u, MatOut dx,
                      MatOut du) const override;

 private:
  int thrust_offset_;
  double epsilon_N_;
  VectorLayout layout_;
};

}  // namespace wolf
