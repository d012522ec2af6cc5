#pragma once
// `wolf summarize`: statistics of many result files (a campaign), per mode.
// Inputs are result files or manifests (scripts/montecarlo.sh's CSV: a run
// counts as failed unless its status is ok and its file is complete).
#include <map>
#include <string>
#include <vector>

#include "wolf/core/statistics.hpp"
#include "wolf/games/game_plugin.hpp"

namespace wolf {

struct ModeSummary {
  std::string mode;
  int runs = 0;        // including failures
  int failures = 0;    // failed, missing or incomplete runs
  int accounted = 0;   // completed runs with constraint accounting
  int violations = 0;  // of those, runs that violated any constraint
  // Per violated constraint (by name): the worst margin of each run that
  // violated it (< 0; /metrics/constraints).
  std::map<std::string, std::vector<double>> violated_margins;
  Interval violation_ci{0.0, 0.0};             // 95 % Wilson interval of the violation rate
  std::vector<double> scp_iterations;          // per solve (per step in falcon-rh)
  std::vector<double> step_times_s;            // per solve (per step in falcon-rh)
  std::vector<double> worst_tube_utilisation;  // per wolf run: worst over agents and time
  // Receding-horizon runs (those with /solver/steps): the steps that flew a
  // fallback, and of those the steps past the last flyable plan's look-ahead
  // (/solver/summary@steps_beyond_flyable_plans; files without it add none),
  // each with the number of runs that had any.
  int receding_horizon_runs = 0;
  int fallback_steps = 0, runs_with_fallbacks = 0;
  int uncovered_steps = 0, runs_with_uncovered_steps = 0;
  // The games' summary fields (GamePlugin::summary_fields), by game key: one
  // value per completed run that has it.
  std::map<std::string, CampaignFields> games;
};

// Throws InputError for an input that is neither a readable manifest nor a file name.
std::vector<ModeSummary> summarize_runs(const std::vector<std::string>& inputs);

std::string format_summary_text(const std::vector<ModeSummary>& summaries);
std::string format_summary_json(const std::vector<ModeSummary>& summaries);

}  // namespace wolf
