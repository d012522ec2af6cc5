#include "wolf/tube/plan_reference.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace wolf {

PlanTubeReference::PlanTubeReference(const TubeModel& model, Eigen::MatrixXd X, Eigen::MatrixXd U,
                                     double t0_s, double dt_s)
    : model_(model),
      X_(std::move(X)),
      U_(std::move(U)),
      t0_s_(t0_s),
      dt_s_(dt_s),
      rk4_(model),
      x_(model.state_dim()),
      t_cached_(std::numeric_limits<double>::quiet_NaN()) {
  // The knots after the first are replaced by the rollout of the plan's
  // controls: a plan that stopped short of convergence keeps dynamics
  // defects at its knots, and the nominal must stay continuous (and follow
  // the dynamics) for the sliding variable to measure a real deviation.
  for (Eigen::Index k = 0; k + 1 < X_.cols() && k < U_.cols(); ++k) {
    Eigen::VectorXd next(X_.rows());
    rk4_.step(t0_s_ + static_cast<double>(k) * dt_s_, dt_s_, X_.col(k), U_.col(k), next);
    X_.col(k + 1) = next;
  }
}

int PlanTubeReference::knot_before(double t) const {
  const auto K = static_cast<int>(U_.cols());
  return std::clamp(static_cast<int>(std::floor((t - t0_s_) / dt_s_)), 0, K - 1);
}

void PlanTubeReference::advance_to(double t) const {
  if (t == t_cached_) return;
  const int k = knot_before(t);
  const double tau = t - (t0_s_ + k * dt_s_);
  if (tau == 0.0) {
    x_ = X_.col(k);
  } else {
    rk4_.step(t0_s_ + k * dt_s_, tau, X_.col(k), U_.col(k), x_);
  }
  t_cached_ = t;
}

double PlanTubeReference::sample(double t, VecOut x_star, VecOut u_star, VecOut phi) const {
  advance_to(t);
  const int n = model_.core().state_dim(), m = model_.core().control_dim();
  x_star = x_.head(n);
  u_star = U_.col(knot_before(t)).head(m);
  phi = x_.segment(model_.phi_offset(), model_.pairs());
  return x_(model_.alpha_offset());
}

Eigen::VectorXd PlanTubeReference::tube_state(double t) const {
  advance_to(t);
  return x_.segment(model_.tube_offset(), model_.bounds().tube_dim());
}

std::vector<double> PlanTubeReference::breakpoints() const {
  std::vector<double> b;
  for (Eigen::Index k = 1; k < U_.cols(); ++k) b.push_back(t0_s_ + k * dt_s_);
  return b;
}

}  // namespace wolf
