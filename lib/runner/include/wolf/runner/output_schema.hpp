#pragma once
// The result file's format (HDF5, schema version kSchemaVersion of
// core/version.hpp): every
// dataset a run may write, the games' (GamePlugin::outputs) included.
// write_run_file refuses a dataset it does not declare, and
// docs/output-format.md is its output (`wolf schema`; a test keeps the two
// equal).
#include <string>
#include <vector>

#include "wolf/io/output_schema.hpp"

namespace wolf {

// The paths the runner writes and `wolf summarize` reads, named once.
namespace output_path {
inline constexpr char kConstraints[] = "/metrics/constraints";
inline constexpr char kSteps[] = "/solver/steps";
inline constexpr char kStepIterations[] = "/solver/step_iterations";
inline constexpr char kIterations[] = "/solver/iterations";
inline constexpr char kSolverSummary[] = "/solver/summary";  // a group with attributes
// kSolverSummary's count of the steps that flew a fallback past the last
// flyable plan's look-ahead (receding-horizon modes).
inline constexpr char kStepsBeyondFlyablePlans[] = "steps_beyond_flyable_plans";
inline constexpr char kTube[] = "/metrics/tube";  // a group with attributes
inline constexpr char kUtilisation[] = "/metrics/tube/utilisation";
inline constexpr char kWorstUtilisation[] = "/metrics/tube/worst_utilisation";
inline constexpr char kBoundRatios[] = "/metrics/tube/bound_ratios";
inline constexpr char kWorstBoundRatios[] = "/metrics/tube/worst_bound_ratios";
}  // namespace output_path

std::vector<OutputSection> output_schema();

// docs/output-format.md: the root attributes, the sections' tables, the
// group attributes.
std::string output_format_document();

}  // namespace wolf
