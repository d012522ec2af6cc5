// Tube invariance of the sliding-mode ancillary controller: a double
// integrator tracking a nominal trajectory under a bounded disturbance
// (constant push at the bound, and a square wave) keeps its sliding variable
// inside the dynamic boundary layer |s| <= Phi(t); without the controller the
// error leaves it. The position error stays under the integrated bound
// P' = -lambda P + Phi (tube_model.hpp) and, while the layer shrinks, not
// under the paper's Phi / alpha.
#include <gtest/gtest.h>

#include <cmath>

#include "wolf/dynamics/linear_model.hpp"
#include "wolf/sim/truth_simulator.hpp"
#include "wolf/tube/sliding_mode.hpp"

namespace wolf {
namespace {

constexpr double kD = 0.05, kEta = 0.01, kAlpha = 0.5, kPhi0 = 0.3, kLambda = 0.8;
constexpr double kA = 0.3, kP0 = 1.0, kV0 = -0.2;

double relaxing_phi(double t) {
  const double ss = (kD + kEta) / kAlpha;  // Phi' = -alpha Phi + D + eta
  return ss + (kPhi0 - ss) * std::exp(-kAlpha * t);
}

double fixed_alpha(double) {
  return kAlpha;
}

// Nominal: constant acceleration kA from (kP0, kV0) with the tube phi(t),
// alpha(t) (layer breakpoints: where alpha jumps).
class Nominal final : public TubeReference {
 public:
  Nominal(double (*phi)(double) = relaxing_phi, double (*alpha)(double) = fixed_alpha,
          std::vector<double> switches = {})
      : phi_(phi), alpha_(alpha), switches_(std::move(switches)) {}
  double sample(double t, VecOut x, VecOut u, VecOut p) const override {
    x << kP0 + kV0 * t + 0.5 * kA * t * t, kV0 + kA * t;
    u << kA;
    p << phi_(t);
    return alpha_(t);
  }
  std::vector<double> breakpoints() const override { return switches_; }

 private:
  double (*phi_)(double);
  double (*alpha_)(double);
  std::vector<double> switches_;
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
    worst = std::max(worst, std::abs(s) / relaxing_phi(r.t_s(k)));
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

// A layer grown at a low cutoff frequency, then shrunk at alpha = lambda (the
// largest the configuration allows): Phi(t) in closed form per phase.
constexpr double kAlphaLow = 0.05, kSwitch_s = 150.0;

double shrinking_alpha(double t) {
  return t < kSwitch_s ? kAlphaLow : kLambda;
}

double shrinking_phi(double t) {
  auto relax = [](double phi0, double alpha, double tau) {
    const double ss = (kD + kEta) / alpha;
    return ss + (phi0 - ss) * std::exp(-alpha * tau);
  };
  const double grown = relax(kPhi0, kAlphaLow, std::min(t, kSwitch_s));
  return t < kSwitch_s ? grown : relax(grown, kLambda, t - kSwitch_s);
}

TEST(SlidingMode, PositionErrorStaysUnderTheIntegratedBoundNotUnderPhiOverAlpha) {
  const LinearModel model = make_double_integrator(1);
  const Nominal nominal(shrinking_phi, shrinking_alpha, {kSwitch_s});
  const SlidingModeController controller(model, pair(), nominal);
  const ConstantPush push;  // drives s to D / alpha, near the layer's edge
  Eigen::VectorXd x0(2), x_star(2), u_star(1), p(1);
  nominal.sample(0.0, x_star, u_star, p);
  x0 = x_star;  // a plan starts at the measured state: zero error
  IntegratorSettings settings;
  settings.rtol = settings.atol = 1e-10;
  constexpr double kEnd_s = kSwitch_s + 20.0, kDt_s = 0.01;
  const TruthResult r =
      simulate_truth({{&model, &controller, &push, x0}}, 0.0, kEnd_s, kDt_s, settings);
  ASSERT_EQ(r.status, SimStatus::kSuccess);
  // P' = -lambda P + Phi(t), P(0) = 0, by RK4 on the output grid.
  auto rate = [](double t, double bound) { return -kLambda * bound + shrinking_phi(t); };
  double bound = 0.0, worst_integrated = 0.0, worst_velocity = 0.0, worst_paper = 0.0;
  for (Eigen::Index k = 0; k < r.t_s.size(); ++k) {
    const double t = r.t_s(k);
    if (k > 0) {
      const double h = t - r.t_s(k - 1), t0 = r.t_s(k - 1);
      const double k1 = rate(t0, bound), k2 = rate(t0 + h / 2, bound + h / 2 * k1),
                   k3 = rate(t0 + h / 2, bound + h / 2 * k2), k4 = rate(t, bound + h * k3);
      bound += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    nominal.sample(t, x_star, u_star, p);
    const Eigen::Vector2d err = r.agents[0].x.row(k).transpose() - x_star;
    const double phi_t = shrinking_phi(t);
    if (t > 1.0) worst_integrated = std::max(worst_integrated, std::abs(err(0)) / bound);
    worst_velocity = std::max(worst_velocity, std::abs(err(1)) - (phi_t + kLambda * bound));
    worst_paper = std::max(worst_paper, std::abs(err(0)) / (phi_t / shrinking_alpha(t)));
  }
  EXPECT_LE(worst_integrated, 1.0 + 1e-6);
  // Tight: the push holds s at D / (D + eta) = 0.83 of the layer.
  EXPECT_GT(worst_integrated, 0.8);
  EXPECT_LE(worst_velocity, 1e-8);
  // Phi / alpha falls at alpha = lambda while the error decays at lambda
  // from behind its steady value: it overshoots by half.
  EXPECT_GT(worst_paper, 1.4);
}

}  // namespace
}  // namespace wolf
