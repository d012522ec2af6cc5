#pragma once
// Inputs of the truth simulation: the control law each agent flies and the
// additive disturbance acting in the span of its control input.
//
// Both are evaluated inside the integrator's right-hand side, so a feedback
// law (the sliding-mode ancillary controller) sees the true state. Laws that
// jump in time declare their breakpoints; the simulator stops and restarts the
// integrator there and evaluates each law inside one interval only.
#include <Eigen/Core>
#include <vector>

#include "wolf/dynamics/model.hpp"

namespace wolf {

class ControlLaw {
 public:
  virtual ~ControlLaw() = default;
  virtual int control_dim() const = 0;
  // u = law(t, x) for the agent's true state x; assigns u.
  virtual void control(double t, const VecRef& x, VecOut u) const = 0;
  // Times where the law is discontinuous in t (the simulator restarts there).
  virtual std::vector<double> breakpoints() const { return {}; }
};

// Zero-order-hold schedule: u = u_j on [t_start_j, t_end_j), zero elsewhere.
class PiecewiseConstantControl final : public ControlLaw {
 public:
  struct Segment {
    double t_start_s;
    double t_end_s;
    Eigen::VectorXd u;
  };
  // Throws std::invalid_argument on overlapping, empty or mis-sized segments.
  PiecewiseConstantControl(int control_dim, std::vector<Segment> segments);

  int control_dim() const override { return control_dim_; }
  void control(double t, const VecRef& x, VecOut u) const override;
  std::vector<double> breakpoints() const override;

 private:
  int control_dim_;
  std::vector<Segment> segments_;  // sorted by start time
};

class Disturbance {
 public:
  virtual ~Disturbance() = default;
  // d(t) added to the applied control u (so it lies in the span of B);
  // may scale with |u| (the paper bounds it by a fraction of the control).
  virtual void disturbance(double t, const VecRef& u, VecOut d) const = 0;
  virtual std::vector<double> breakpoints() const { return {}; }
};

}  // namespace wolf
