// Truth propagation speed: two spacecraft (12 states each) near a 500 km
// chief over the paper's 2850 s game, CVODE Adams at rtol = atol = 1e-9, 1 s
// outputs, scripted thrust and torque segments (restarts at each breakpoint).
// Run: build/tests/benchmarks/bench_truth_propagation --benchmark_repetitions=5
#include <benchmark/benchmark.h>

#include <numbers>

#include "wolf/dynamics/spacecraft_model.hpp"
#include "wolf/sim/truth_simulator.hpp"

namespace wolf {
namespace {

void BM_TwoSpacecraft2850s(benchmark::State& state) {
  KeplerElements el;
  el.semi_major_axis_m = 6878137.0;
  el.inclination_rad = 97.4 * std::numbers::pi / 180.0;
  const ChiefOrbit chief(el);
  Eigen::Matrix3d J = Eigen::Vector3d(10.0, 12.0, 8.0).asDiagonal();
  const auto inspector = make_spacecraft_model(chief, {100.0, J});
  const auto target = make_spacecraft_model(chief, {120.0, J});
  auto segment = [](double t0, double t1, double fy, double tz) {
    Eigen::VectorXd u = Eigen::VectorXd::Zero(6);
    u(1) = fy;
    u(5) = tz;
    return PiecewiseConstantControl::Segment{t0, t1, u};
  };
  std::vector<PiecewiseConstantControl::Segment> segments;
  for (int j = 0; j < 10; ++j)
    segments.push_back(segment(250.0 * j, 250.0 * j + 60.0, j % 2 ? 0.3 : -0.3, 0.01));
  const PiecewiseConstantControl schedule(6, segments);
  Eigen::VectorXd x1(12), x2(12);
  x1 << 0, -200, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0.001;
  x2 << 50, 100, 20, 0, -0.1107, 0, 0.1, 0, 0, 0, 0.0011, 0.05;
  const IntegratorSettings settings;  // Adams, rtol = atol = 1e-9
  long steps = 0;
  for (auto _ : state) {
    const TruthResult r = simulate_truth(
        {{inspector.get(), &schedule, nullptr, x1}, {target.get(), &schedule, nullptr, x2}}, 0.0,
        2850.0, 1.0, settings);
    if (r.status != SimStatus::kSuccess) state.SkipWithError(r.message.c_str());
    steps = r.steps;
    benchmark::DoNotOptimize(r.agents[0].x.data());
  }
  state.counters["cvode_steps"] = static_cast<double>(steps);
}
BENCHMARK(BM_TwoSpacecraft2850s)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace wolf

BENCHMARK_MAIN();
