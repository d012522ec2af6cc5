// Sampled disturbance: bounded by the fraction of the applied control in
// every control block, at the bound in worst-case mode, piecewise constant in
// direction, reproducible from the seed and independent across agents.
#include <gtest/gtest.h>

#include "wolf/dynamics/spacecraft_model.hpp"
#include "wolf/sim/sampled_disturbance.hpp"

namespace wolf {
namespace {

Eigen::VectorXd control(double t) {
  Eigen::VectorXd u(6);
  u << 0.5 * std::sin(t), 0.2, -0.3 * std::cos(0.1 * t), 0.01, -0.02 * t / 100.0, 0.03;
  return u;
}

Eigen::MatrixXd sample(const SampledDisturbance& d, int count, double dt) {
  Eigen::MatrixXd out(6, count);
  for (int k = 0; k < count; ++k) {
    Eigen::VectorXd dk(6);
    d.disturbance(k * dt, control(k * dt), dk);
    out.col(k) = dk;
  }
  return out;
}

TEST(SampledDisturbance, BoundedByTheFractionOfEachControlBlock) {
  const VectorLayout layout = spacecraft_control_layout();
  for (auto process :
       {DisturbanceSettings::Process::kRandom, DisturbanceSettings::Process::kWorstCase}) {
    const DisturbanceSettings s{0.03, 10.0, process};
    const SampledDisturbance d(layout, s, 42, 0, 100.0);
    for (int k = 0; k <= 200; ++k) {
      const double t = 0.5 * k;
      Eigen::VectorXd dk(6);
      const Eigen::VectorXd u = control(t);
      d.disturbance(t, u, dk);
      for (int b = 0; b < 2; ++b) {
        const double bound = 0.03 * u.segment<3>(3 * b).norm();
        EXPECT_LE(dk.segment<3>(3 * b).norm(), bound * (1.0 + 1e-12)) << t;
        if (process == DisturbanceSettings::Process::kWorstCase) {
          EXPECT_NEAR(dk.segment<3>(3 * b).norm(), bound, 1e-12 * (1.0 + bound));
        }
      }
    }
  }
}

TEST(SampledDisturbance, DirectionIsPiecewiseConstantOverIntervals) {
  const SampledDisturbance d(spacecraft_control_layout(),
                             {0.03, 10.0, DisturbanceSettings::Process::kRandom}, 7, 0, 60.0);
  const Eigen::VectorXd u = control(1.0);  // same input: only the direction changes with t
  Eigen::VectorXd a(6), b(6), c(6);
  d.disturbance(10.0, u, a);
  d.disturbance(19.99, u, b);
  d.disturbance(20.0, u, c);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  const std::vector<double> bp = d.breakpoints();
  ASSERT_GE(bp.size(), 6u);
  EXPECT_DOUBLE_EQ(bp[0], 10.0);
  EXPECT_DOUBLE_EQ(bp[4], 50.0);
}

TEST(SampledDisturbance, ReproducibleFromTheSeedAndIndependentAcrossAgents) {
  const VectorLayout layout = spacecraft_control_layout();
  const DisturbanceSettings s{0.03, 5.0, DisturbanceSettings::Process::kRandom};
  const Eigen::MatrixXd a = sample(SampledDisturbance(layout, s, 1234, 0, 100.0), 100, 1.0);
  const Eigen::MatrixXd again = sample(SampledDisturbance(layout, s, 1234, 0, 100.0), 100, 1.0);
  const Eigen::MatrixXd other_seed =
      sample(SampledDisturbance(layout, s, 1235, 0, 100.0), 100, 1.0);
  const Eigen::MatrixXd other_agent =
      sample(SampledDisturbance(layout, s, 1234, 1, 100.0), 100, 1.0);
  EXPECT_EQ(a, again);
  EXPECT_GT((a - other_seed).norm(), 1e-3 * a.norm());
  EXPECT_GT((a - other_agent).norm(), 1e-3 * a.norm());
  // A known value pins the generator (SplitMix64 reference output for seed 0).
  SplitMix64 rng(0);
  EXPECT_EQ(rng.next(), 0xE220A8397B1DCDAFULL);
}

}  // namespace
}  // namespace wolf
