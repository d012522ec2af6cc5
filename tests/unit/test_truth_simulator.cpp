// CVODE truth propagation: zero-order-hold segments against the closed form,
// feedback and disturbance hooks, typed failures, exceptions from callbacks.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "wolf/dynamics/linear_model.hpp"
#include "wolf/sim/truth_simulator.hpp"

namespace wolf {
namespace {

Eigen::VectorXd vec(std::initializer_list<double> v) {
  Eigen::VectorXd x(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double e : v) x(i++) = e;
  return x;
}

TEST(TruthSimulator, PiecewiseConstantAccelerationMatchesClosedForm) {
  const LinearModel model = make_double_integrator(1);
  const PiecewiseConstantControl schedule(1, {{0.0, 2.0, vec({1.0})}, {3.0, 5.5, vec({-0.5})}});
  IntegratorSettings settings;
  settings.rtol = 1e-12;
  settings.atol = 1e-12;
  const TruthResult r =
      simulate_truth({{&model, &schedule, nullptr, vec({0.5, 0.2})}}, 0.0, 7.3, 1.0, settings);
  ASSERT_EQ(r.status, SimStatus::kSuccess) << r.message;
  ASSERT_EQ(r.t_s.size(), 9);  // 0..7 and 7.3
  EXPECT_DOUBLE_EQ(r.t_s(8), 7.3);

  // Exact piecewise-quadratic solution.
  auto exact = [](double t) {
    double p = 0.5, v = 0.2, t0 = 0.0;
    const double knots[] = {2.0, 3.0, 5.5, 1e9};
    const double accel[] = {1.0, 0.0, -0.5, 0.0};
    for (int j = 0; j < 4; ++j) {
      const double dt = std::min(t, knots[j]) - t0;
      if (dt <= 0) break;
      p += v * dt + 0.5 * accel[j] * dt * dt;
      v += accel[j] * dt;
      t0 = knots[j];
    }
    return Eigen::Vector2d(p, v);
  };
  for (Eigen::Index k = 0; k < r.t_s.size(); ++k) {
    const Eigen::Vector2d ref = exact(r.t_s(k));
    EXPECT_NEAR(r.agents[0].x(k, 0), ref(0), 1e-9) << "t=" << r.t_s(k);
    EXPECT_NEAR(r.agents[0].x(k, 1), ref(1), 1e-9) << "t=" << r.t_s(k);
  }
  // Recorded controls are right-continuous: the value from each time on.
  EXPECT_EQ(r.agents[0].u(1, 0), 1.0);   // t = 1
  EXPECT_EQ(r.agents[0].u(2, 0), 0.0);   // t = 2, first segment ended
  EXPECT_EQ(r.agents[0].u(3, 0), -0.5);  // t = 3, second segment starts
  EXPECT_EQ(r.agents[0].u(6, 0), 0.0);   // t = 6
  EXPECT_TRUE(r.agents[0].d.isZero());
}

// u = -k x, evaluated inside the right-hand side on the true state.
class ProportionalFeedback final : public ControlLaw {
 public:
  int control_dim() const override { return 1; }
  void control(double, const VecRef& x, VecOut u) const override { u(0) = -0.7 * x(0); }
};

class ConstantDisturbance final : public Disturbance {
 public:
  void disturbance(double, const VecRef&, VecOut d) const override { d(0) = 0.35; }
};

TEST(TruthSimulator, FeedbackLawAndDisturbanceActInsideTheRightHandSide) {
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(1, 1), B = Eigen::MatrixXd::Ones(1, 1);
  const LinearModel model(A, B);
  const ProportionalFeedback law;
  const ConstantDisturbance disturbance;
  IntegratorSettings settings;
  settings.rtol = 1e-12;
  settings.atol = 1e-12;
  const TruthResult r =
      simulate_truth({{&model, &law, &disturbance, vec({2.0})}}, 0.0, 5.0, 0.5, settings);
  ASSERT_EQ(r.status, SimStatus::kSuccess);
  // x' = -0.7 x + 0.35 -> x = 0.5 + 1.5 exp(-0.7 t)
  for (Eigen::Index k = 0; k < r.t_s.size(); ++k) {
    const double t = r.t_s(k);
    const double x = 0.5 + 1.5 * std::exp(-0.7 * t);
    EXPECT_NEAR(r.agents[0].x(k, 0), x, 1e-9);
    EXPECT_NEAR(r.agents[0].u(k, 0), -0.7 * x, 1e-9);
    EXPECT_EQ(r.agents[0].d(k, 0), 0.35);
  }
}

TEST(TruthSimulator, StepLimitIsATypedFailureWithTheReachedOutputs) {
  const LinearModel model = make_double_integrator(1);
  const PiecewiseConstantControl schedule(1, {{0.0, 100.0, vec({1.0})}});
  IntegratorSettings settings;
  settings.max_steps = 3;
  settings.rtol = 1e-12;
  const TruthResult r =
      simulate_truth({{&model, &schedule, nullptr, vec({0.0, 0.0})}}, 0.0, 100.0, 50.0, settings);
  EXPECT_EQ(r.status, SimStatus::kTooMuchWork);
  EXPECT_NE(r.message.find("mxstep"), std::string::npos) << r.message;
  EXPECT_LT(r.t_reached_s, 100.0);
  EXPECT_EQ(r.t_s.size(), r.agents[0].x.rows());
  EXPECT_LT(r.t_s.size(), 3);
}

class ThrowingLaw final : public ControlLaw {
 public:
  int control_dim() const override { return 1; }
  void control(double t, const VecRef&, VecOut u) const override {
    if (t > 1.0) throw std::runtime_error("plan lookup failed");
    u(0) = 0.0;
  }
};

TEST(TruthSimulator, ExceptionsFromCallbacksAreRethrownAfterCvodeReturns) {
  const LinearModel model = make_double_integrator(1);
  const ThrowingLaw law;
  try {
    simulate_truth({{&model, &law, nullptr, vec({0.0, 0.0})}}, 0.0, 5.0, 1.0, {});
    FAIL() << "expected an exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "plan lookup failed");
  }
}

TEST(TruthSimulator, BdfAgreesWithAdams) {
  const LinearModel model = make_double_integrator(2);
  const PiecewiseConstantControl schedule(2, {{0.0, 4.0, vec({0.3, -0.1})}});
  IntegratorSettings adams, bdf;
  adams.rtol = bdf.rtol = 1e-10;
  adams.atol = bdf.atol = 1e-10;
  bdf.method = IntegratorSettings::Method::kBdf;
  const Eigen::VectorXd x0 = vec({1.0, 2.0, 0.1, -0.2});
  const TruthResult a = simulate_truth({{&model, &schedule, nullptr, x0}}, 0.0, 10.0, 1.0, adams);
  const TruthResult b = simulate_truth({{&model, &schedule, nullptr, x0}}, 0.0, 10.0, 1.0, bdf);
  ASSERT_EQ(b.status, SimStatus::kSuccess) << b.message;
  EXPECT_LT((a.agents[0].x - b.agents[0].x).cwiseAbs().maxCoeff(), 1e-7);
}

TEST(TruthSimulator, RejectsInconsistentInput) {
  const LinearModel model = make_double_integrator(1);
  const PiecewiseConstantControl schedule(1, {});
  EXPECT_THROW(simulate_truth({{&model, &schedule, nullptr, vec({0.0})}}, 0.0, 1.0, 1.0, {}),
               std::invalid_argument);
  EXPECT_THROW(simulate_truth({{&model, &schedule, nullptr, vec({0.0, 0.0})}}, 1.0, 1.0, 1.0, {}),
               std::invalid_argument);
  EXPECT_THROW(PiecewiseConstantControl(1, {{0.0, 2.0, vec({1.0})}, {1.0, 3.0, vec({1.0})}}),
               std::invalid_argument);
}

}  // namespace
}  // namespace wolf
