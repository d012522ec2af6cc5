// WOLF on the sun-blocking game (the performance target): wall time
// per receding-horizon step (median and 90th percentile over the steps of
// the first `duration_s` of the game) and the median SCP iterations per step,
// reported as counters, with each linear solver (second argument: 0 the
// sparse LDL', 1 MUMPS). Run by hand:
//   build/tests/benchmarks/bench_wolf --benchmark_repetitions=3
#include <benchmark/benchmark.h>

#include <filesystem>

#include "wolf/core/statistics.hpp"
#include "wolf/io/hdf5_file.hpp"
#include "wolf/runner/run_modes.hpp"
#include "wolf/scenario/scenario.hpp"

namespace {

void BM_WolfSunBlockingSteps(benchmark::State& state) {
  const std::string source = WOLF_SOURCE_DIR;
  const std::vector<wolf::Override> o = {
      wolf::parse_override("duration_s=" + std::to_string(state.range(0)), 1),
      wolf::parse_override(
          std::string("falcon.ipopt_linear_solver=") + (state.range(1) == 1 ? "mumps" : "ldl"), 2)};
  const wolf::ScenarioSpec scenario =
      wolf::load_scenario(source + "/scenarios/sun_blocking.yaml", o);
  const wolf::ConfigSpec config = wolf::load_config(source + "/configs/space_games.yaml", o);
  const std::string out =
      (std::filesystem::temp_directory_path() / "bench_wolf_sun_blocking.h5").string();
  std::vector<double> times, iterations;
  for (auto _ : state) {
    wolf::run_wolf(scenario, config, {out, 1});
    const wolf::Hdf5Reader h5(out);
    const Eigen::MatrixXd steps = h5.read_matrix("/solver/steps");
    for (Eigen::Index k = 0; k < steps.rows(); ++k) {
      iterations.push_back(steps(k, 1));
      times.push_back(steps(k, 3));
    }
  }
  state.counters["median_step_s"] = wolf::percentile(times, 0.5);
  state.counters["p90_step_s"] = wolf::percentile(times, 0.9);
  state.counters["median_scp_iterations"] = wolf::percentile(iterations, 0.5);
  state.counters["steps"] = static_cast<double>(times.size());
  std::filesystem::remove(out);
}
BENCHMARK(BM_WolfSunBlockingSteps)
    ->Args({600, 0})
    ->Args({600, 1})
    ->Unit(benchmark::kSecond)
    ->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
