#pragma once
// `wolf run` in propagate mode: every agent flies its scripted open-loop
// schedule through the CVODE truth simulation; the result file is written
// atomically and a short text summary is returned.
#include <cstdint>
#include <string>

#include "wolf/io/scenario.hpp"

namespace wolf {

struct RunOptions {
  std::string output_path;
  std::uint64_t seed = 0;
};

struct RunReport {
  std::string summary;  // human-readable, several lines
  double wall_time_s = 0.0;
};

// Throws RunError when the propagation fails (nothing is written then).
RunReport run_propagation(const ScenarioSpec& scenario, const ConfigSpec& config,
                          const RunOptions& options);

}  // namespace wolf
