#pragma once
// The run modes of `wolf run`:
// - propagate: every agent flies its scripted open-loop schedule;
// - falcon: one FALCON solve over the whole duration, then the truth
//   simulation flies the open-loop plan (the paper's open-loop baseline);
// - falcon-rh: FALCON in a receding-horizon loop: every replanning interval
//   the truth state is measured, the game is solved over the look-ahead from
//   it (warm-started from the previous plan shifted in time), and the plan is
//   flown until the next replan (the paper's second baseline);
// - wolf: the same loop on WOLF's tube game (tube_game.hpp: dynamic tubes,
//   tightened constraints and control bounds), each agent's sliding-mode
//   ancillary controller tracking the current plan inside the truth
//   simulation; the tube utilisation is written to /metrics/tube.
// All write the result file atomically and return a short text summary.
#include <cstdint>
#include <string>
#include <vector>

#include "wolf/runner/build_agents.hpp"
#include "wolf/scenario/scenario.hpp"
#include "wolf/sim/truth_simulator.hpp"

namespace wolf {

struct RunOptions {
  std::string output_path;
  std::uint64_t seed = 0;
  bool progress = false;  // a progress line on stderr during receding-horizon runs
};

struct RunReport {
  std::string summary;  // human-readable, several lines
  double wall_time_s = 0.0;
};

// Throw RunError when the truth simulation fails (nothing is written then),
// InputError when the scenario does not fit the mode.
RunReport run_propagation(const ScenarioSpec& scenario, const ConfigSpec& config,
                          const RunOptions& options);
RunReport run_falcon(const ScenarioSpec& scenario, const ConfigSpec& config,
                     const RunOptions& options);
RunReport run_receding_horizon(const ScenarioSpec& scenario, const ConfigSpec& config,
                               const RunOptions& options);
RunReport run_wolf(const ScenarioSpec& scenario, const ConfigSpec& config,
                   const RunOptions& options);

// Shared by the modes: fly the agents under `laws` (one per agent) through the
// truth simulation over the scenario's duration; throws RunError on failure.
// The scenario's disturbance (if any) is sampled from `seed`. Samples every
// output.dt_s / subdivision (the accounting's finer grid: check_subdivision).
TruthResult fly(const ScenarioSpec& scenario, const ConfigSpec& config, const BuiltScenario& built,
                const std::vector<const ControlLaw*>& laws, std::uint64_t seed,
                const std::vector<const CoupledState*>& coupled = {}, int subdivision = 1);
// The same over [t0, tf] from the agents' states x0 (and the coupled states'
// values, empty: their initial values): one segment of a receding-horizon run.
TruthResult fly_segment(const ScenarioSpec& scenario, const ConfigSpec& config,
                        const BuiltScenario& built, const std::vector<const ControlLaw*>& laws,
                        std::uint64_t seed, const std::vector<const CoupledState*>& coupled,
                        double t0, double tf, const std::vector<Eigen::VectorXd>& x0,
                        const std::vector<Eigen::VectorXd>& coupled_initial, int subdivision = 1);
// How many accounting samples per recorded one: output.dt_s over at most
// output.check_dt_s (the path constraints are checked between the recorded
// samples too, whatever output.dt_s is).
int check_subdivision(const ConfigSpec& config);
// Every m-th sample of a run flown with subdivision m, and its last: the
// samples at output.dt_s (CVODE's step sequence does not depend on the output
// times, so they are the ones a run at output.dt_s records).
TruthResult every_nth(const TruthResult& fine, int m);
std::string truth_summary(const BuiltScenario& built, const TruthResult& truth);

}  // namespace wolf
