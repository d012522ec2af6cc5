#pragma once
// Writes a run's result file (HDF5 schema v1, documented in
// docs/output-format.md). The file is written under a temporary name and renamed
// onto `path` only after every dataset and the `complete` flag are written.
#include <cstdint>
#include <functional>
#include <string>

#include "wolf/falcon/best_response_iteration.hpp"
#include "wolf/falcon/falcon_solver.hpp"
#include "wolf/falcon/nash_certificate.hpp"
#include "wolf/io/hdf5_file.hpp"
#include "wolf/runner/build_agents.hpp"
#include "wolf/scenario/scenario.hpp"
#include "wolf/sim/truth_simulator.hpp"

namespace wolf {

// What a FALCON solve adds to the result file.
struct FalconRecord {
  const Game* game = nullptr;
  const FalconResult* result = nullptr;
  const std::vector<NashGap>* nash_gaps = nullptr;  // empty when the certificate is off
  std::vector<InequalityBlock> blocks;              // rows of the multipliers
  // falcon.best_response_rounds > 0 only.
  const BestResponseIteration* best_responses = nullptr;
};

struct RunRecord {
  const ScenarioSpec* scenario = nullptr;
  const ConfigSpec* config = nullptr;
  const BuiltScenario* built = nullptr;
  const TruthResult* truth = nullptr;
  std::uint64_t seed = 0;
  std::string mode;
  double wall_time_s = 0.0;
  const FalconRecord* falcon = nullptr;  // --mode falcon only
  // Writes further groups (game metrics) before the file is marked complete.
  std::function<void(Hdf5Writer&)> write_metrics;
};

void write_run_file(const std::string& path, const RunRecord& record);

// `data` (one row per sample) at `path`, with the attributes `columns` and
// `units` of `layout`'s columns from `first_column` on (one per data column).
void write_with_columns(Hdf5Writer& h5, const std::string& path, const Eigen::MatrixXd& data,
                        const VectorLayout& layout, int first_column = 0);

// FALCON's iteration log at `path` (one row per SCP iteration; attribute
// `columns`); with `steps` (one per record) a leading column naming the
// receding-horizon step of each iteration.
void write_iteration_log(Hdf5Writer& h5, const std::string& path,
                         const std::vector<IterationRecord>& log,
                         const std::vector<int>& steps = {});

}  // namespace wolf
