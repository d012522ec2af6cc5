#pragma once
// Continuous-time dynamics xdot = f(t, x, u) of one agent, with exact
// Jacobians A = df/dx and B = df/du.
//
// Models are immutable after construction and allocate nothing in their hot
// methods (buffers a hot method needs are members sized at its first call),
// so one instance can serve the planner and the truth simulation; a model is
// used by one thread at a time.
// Time enters explicitly: the relative-orbit model is time-varying on an
// elliptic chief orbit.
#include <Eigen/Core>

#include "wolf/core/finite_difference.hpp"
#include "wolf/dynamics/layout.hpp"

namespace wolf {

using VecRef = Eigen::Ref<const Eigen::VectorXd>;
using VecOut = Eigen::Ref<Eigen::VectorXd>;
using MatOut = Eigen::Ref<Eigen::MatrixXd>;

class DynamicsModel {
 public:
  virtual ~DynamicsModel() = default;

  virtual const VectorLayout& state_layout() const = 0;
  virtual const VectorLayout& control_layout() const = 0;
  int state_dim() const { return state_layout().size(); }
  int control_dim() const { return control_layout().size(); }

  // xdot = f(t, x, u); xdot is assigned, never accumulated.
  virtual void dynamics(double t, const VecRef& x, const VecRef& u, VecOut xdot) const = 0;
  // A (n x n) and B (n x m) are assigned completely.
  virtual void jacobians(double t, const VecRef& x, const VecRef& u, MatOut A, MatOut B) const = 0;
  // H ((n+m) x (n+m), assigned): the Hessian in (x, u) of a' f(t, x, u), not
  // symmetrised. By default central differences of the weighted Jacobian
  // [A' a; B' a] in every column (forward ones miss by the step over a
  // smoothing scale: 1e-3 relative on a norm smoothed at 1e-3); a model that
  // knows its structure (a linear model, a stack of independent parts) does
  // less work.
  virtual void weighted_hessian(double t, const VecRef& x, const VecRef& u, const VecRef& a,
                                MatOut H) const;

  // Truth propagation keeps some parameterisations in their valid set by
  // switching at the roots of event functions (MRP shadow sets). Planning does
  // not switch; it constrains |sigma| <= 1 instead.
  virtual int event_count() const { return 0; }
  // Assigns the event functions; an event fires when one crosses zero upward.
  virtual void event_functions(const VecRef& /*x*/, VecOut /*g*/) const {}
  // Applies the switch of event `index` to the state in place.
  virtual void apply_event(int /*index*/, VecOut /*x*/) const {}

 private:
  // The default weighted_hessian's buffers.
  struct HessianWorkspace {
    Eigen::MatrixXd A, B;
    Eigen::VectorXd w;
    CentralDifferenceWorkspace differences;
  };
  mutable HessianWorkspace hessian_ws_;
};

// Adds a part's Hessian H_part, in the part's own (x, u) (n states, m
// controls), into H, a model's Hessian in its (x, u) with N states, where the
// part's states start at x_offset and its controls at u_offset.
void add_part_hessian(const Eigen::Ref<const Eigen::MatrixXd>& H_part, int n, int m, int N,
                      int x_offset, int u_offset, MatOut H);

}  // namespace wolf
