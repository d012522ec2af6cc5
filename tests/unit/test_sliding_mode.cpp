// Tube invariance of the sliding-mode ancillary controller: a double
// integrator tracking a nominal trajectory under a bounded disturbance
// (constant push at the bound, and a square wave) keeps its sliding variable
// inside the dynamic boundary layer |s| <= Phi(t); without the controller the
// error leaves it.
#include <gtest/gtest.h>

#include <cmath>

#include "wolf/dynamics/linear_model.hpp"
#include "wolf/sim/truth_simulator.hpp"
#include "wolf/tube/sliding_mode.hpp"

namespace wolf {
namespace {

constexpr double kD = 0.05, kEta = 0.01, kAlpha = 0.5, kPhi0 = 0.3, kLambda = 0.8;
constexpr double kA = 0.3, kP0 = 1.0, kV0 = -0.2;

double phi(double t) {
  const double ss = (kD + kEta) / kAlpha;  // Phi' = -alpha Phi + D + eta
  return ss + (kPhi0 - ss) * std::exp(-kAlpha * t);
}

// Nominal: constant acceleration kA from (kP0, kV0), tube Phi(t), alpha fixed.
class Nominal final : public TubeReference {
 public:
  double sample(double t, VecOut x, VecOut u, VecOut p) const override {
    x << kP0 + kV0 * t + 0.5 * kA * t * t, kV0 + kA * t;
    u << kA;
    p << phi(t);
    return kAlpha;
  }
};

SlidingPairs pair() {
  SlidingPairs p;
  p.position = {0};
  p.velocity = {1};
  p.lambda = Eigen::VectorXd::Constant(1, kLambda);
  return p;
}

double sliding(const SlidingModeController& c, double t, const VecRef& x) {
  Eigen::VectorXd s(1), p(1);
  c.sliding_state(t, x, s, p);
  return s(0);
}

class SquareWave final : public Disturbance {
 public:
  explicit SquareWave(double period) : period_(period) {}
  void disturbance(double t, const VecRef&, VecOut d) const override {
    d(0) = (static_cast<long>(t / period_) % 2 == 0) ? kD : -kD;
  }
  std::vector<double> breakpoints() const override {
    std::vector<double> b;
    for (double t = period_; t < 40.0; t += period_) b.push_back(t);
    return b;
  }

 private:
  double period_;
};

// Largest |s| / Phi over the run, and s at the end.
struct LayerRun {
  double worst_ratio;
  double final_s;
};

LayerRun fly_layer(const ControlLaw& law, const Disturbance& d, const SlidingModeController& s_of) {
  const LinearModel model = make_double_integrator(1);
  Eigen::VectorXd x0(2);
  x0 << kP0 + 0.25, kV0 + 0.05;  // s0 = 0.05 + 0.8 * 0.25 = 0.25 < Phi0
  IntegratorSettings settings;
  settings.rtol = settings.atol = 1e-10;
  const TruthResult r = simulate_truth({{&model, &law, &d, x0}}, 0.0, 30.0, 0.01, settings);
  EXPECT_EQ(r.status, SimStatus::kSuccess);
  double worst = 0.0, s = 0.0;
  for (Eigen::Index k = 0; k < r.t_s.size(); ++k) {
    s = sliding(s_of, r.t_s(k), r.agents[0].x.row(k).transpose());
    worst = std::max(worst, std::abs(s) / phi(r.t_s(k)));
  }
  return {worst, s};
}

class ConstantPush final : public Disturbance {
 public:
  void disturbance(double, const VecRef&, VecOut d) const override { d(0) = kD; }
};

TEST(SlidingMode, BoundaryLayerIsInvariantUnderBoundedDisturbances) {
  const LinearModel model = make_double_integrator(1);
  const Nominal nominal;
  const SlidingModeController controller(model, pair(), nominal);
  const ConstantPush push;
  const SquareWave wave(0.7);
  const LayerRun pushed = fly_layer(controller, push, controller);
  EXPECT_LT(pushed.worst_ratio, 1.0);
  EXPECT_LT(fly_layer(controller, wave, controller).worst_ratio, 1.0);
  // Inside the layer s' = d - alpha s: the push settles at s = D / alpha.
  // The worst ratio is the start's, s0 / Phi0; afterwards s' = d - alpha s
  // settles at D / alpha (e^{-15} of the initial error left at 30 s).
  EXPECT_NEAR(pushed.worst_ratio, 0.25 / kPhi0, 0.02);
  EXPECT_NEAR(pushed.final_s, kD / kAlpha, 1e-6);
}

TEST(SlidingMode, WithoutTheControllerTheErrorLeavesTheLayer) {
  const LinearModel model = make_double_integrator(1);
  const Nominal nominal;
  const SlidingModeController controller(model, pair(), nominal);
  const PiecewiseConstantControl nominal_only(1, {{0.0, 40.0, Eigen::VectorXd::Constant(1, kA)}});
  const ConstantPush push;
  EXPECT_GT(fly_layer(nominal_only, push, controller).worst_ratio, 10.0);
}

}  // namespace
}  // namespace wolf
