#include "wolf/runner/summarize.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "wolf/core/error.hpp"
#include "wolf/games/registry.hpp"
#include "wolf/io/hdf5_file.hpp"
#include "wolf/runner/output_schema.hpp"

namespace wolf {
namespace {

struct RunEntry {
  std::string path;
  bool listed_ok = true;  // the manifest's status (true for direct files)
  std::string mode;       // from the manifest, when the file is unusable
};

std::vector<RunEntry> read_manifest(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError({{path, 0, 0, "", "cannot open manifest"}});
  std::string line;
  std::getline(in, line);  // header
  if (line.rfind("index,seed,mode,status,path", 0) != 0)
    throw InputError({{path, 1, 1, "",
                       "not a WOLF manifest (expected header index,seed,mode,status,path,...)"}});
  std::vector<RunEntry> entries;
  std::vector<Diagnostic> errors;
  for (int number = 2; std::getline(in, line); ++number) {
    if (line.empty()) continue;
    std::vector<std::string> fields;
    std::stringstream ss(line);
    for (std::string f; std::getline(ss, f, ',');) fields.push_back(f);
    if (fields.size() < 5 || fields[4].empty()) {
      errors.push_back({path, number, 1, "",
                        "malformed manifest line (expected index,seed,mode,status,path,...)"});
      continue;
    }
    entries.push_back({fields[4], fields[3] == "ok", fields[2]});
  }
  if (!errors.empty()) throw InputError(errors);
  return entries;
}

// A dataset of a result file with at least `rows` rows and `cols` columns;
// otherwise the file is damaged and its run counts as failed.
Eigen::MatrixXd read_table(const Hdf5Reader& h5, const std::string& path, Eigen::Index rows,
                           Eigen::Index cols) {
  const Eigen::MatrixXd m = h5.read_matrix(path);
  if (m.rows() < rows || m.cols() < cols)
    throw RunError(path + " is damaged: " + std::to_string(m.rows()) + " x " +
                   std::to_string(m.cols()));
  return m;
}

// The index of the column `name` among `columns` (a table's attribute of
// that name, `width` columns wide); -1 when there is none of that name and
// it is `optional`, else the file is damaged.
Eigen::Index column_index(const std::vector<std::string>& columns, const std::string& path,
                          const std::string& name, Eigen::Index width, bool optional = false) {
  for (std::size_t j = 0; j < columns.size(); ++j)
    if (columns[j] == name) {
      if (static_cast<Eigen::Index>(j) >= width)
        throw RunError(path + " is damaged: column '" + name + "' beyond its " +
                       std::to_string(width) + " columns");
      return static_cast<Eigen::Index>(j);
    }
  if (optional) return -1;
  throw RunError(path + " is damaged: no column '" + name + "'");
}

// What one result file adds to its mode's summary; read whole before it
// counts, so a damaged file counts once, as a failure.
ModeSummary read_run(const std::string& path) {
  const Hdf5Reader h5(path);
  if (h5.int_attribute("/", "complete") != 1) throw RunError("incomplete");
  if (!h5.exists("/run") || !h5.exists("/agents")) throw RunError("not a run's result file");
  ModeSummary s;
  s.mode = h5.string_attribute("/", "mode");
  s.runs = 1;
  if (h5.exists(output_path::kConstraints)) {
    const Eigen::MatrixXd table = read_table(h5, output_path::kConstraints, 0, 2);
    const std::vector<std::string> names =
        h5.string_list_attribute(output_path::kConstraints, "constraints");
    if (names.size() != static_cast<std::size_t>(table.rows()))
      throw RunError(std::string(output_path::kConstraints) +
                     " is damaged: " + std::to_string(names.size()) + " names for " +
                     std::to_string(table.rows()) + " rows");
    s.accounted = 1;
    for (Eigen::Index r = 0; r < table.rows(); ++r)
      if (table(r, 1) > 0.0) {
        s.violations = 1;
        s.violated_margins[names[static_cast<std::size_t>(r)]].push_back(table(r, 0));
      }
  }
  if (h5.exists(output_path::kWorstUtilisation))
    s.worst_tube_utilisation.push_back(
        read_table(h5, output_path::kWorstUtilisation, 1, 1).maxCoeff());
  if (h5.exists(output_path::kSteps)) {
    const Eigen::MatrixXd steps = read_table(h5, output_path::kSteps, 1, 1);
    if (!h5.has_attribute(output_path::kSteps, "columns"))
      throw RunError(std::string(output_path::kSteps) + " is damaged: no column names");
    const std::vector<std::string> columns =
        h5.string_list_attribute(output_path::kSteps, "columns");
    const auto column = [&](const std::string& name, bool optional = false) {
      return column_index(columns, output_path::kSteps, name, steps.cols(), optional);
    };
    const Eigen::Index iterations = column("scp_iterations"), time = column("wall_time_s");
    // Absent from files written before the fallback existed.
    const Eigen::Index fallback = column("fallback", /*optional=*/true);
    for (Eigen::Index k = 0; k < steps.rows(); ++k) {
      s.scp_iterations.push_back(steps(k, iterations));
      s.step_times_s.push_back(steps(k, time));
      if (fallback >= 0 && steps(k, fallback) > 0.0) ++s.fallback_steps;
    }
    s.receding_horizon_runs = 1;
    s.runs_with_fallbacks = s.fallback_steps > 0 ? 1 : 0;
    if (h5.has_attribute(output_path::kSolverSummary, output_path::kStepsBeyondFlyablePlans)) {
      const std::int64_t uncovered =
          h5.int_attribute(output_path::kSolverSummary, output_path::kStepsBeyondFlyablePlans);
      if (uncovered < 0 || uncovered > steps.rows())
        throw RunError(std::string(output_path::kSolverSummary) + "@" +
                       output_path::kStepsBeyondFlyablePlans +
                       " is damaged: " + std::to_string(uncovered));
      s.uncovered_steps = static_cast<int>(uncovered);
      s.runs_with_uncovered_steps = uncovered > 0 ? 1 : 0;
    }
  } else if (h5.exists(output_path::kSolverSummary)) {
    s.scp_iterations.push_back(
        static_cast<double>(h5.int_attribute(output_path::kSolverSummary, "iterations")));
    s.step_times_s.push_back(h5.double_attribute(output_path::kSolverSummary, "total_time_s"));
  }
  for (const auto& plugin : game_plugins()) {
    if (!h5.exists("/metrics/" + plugin->key())) continue;
    CampaignFields& fields = s.games[plugin->key()];
    for (const auto& [name, value] : plugin->summarize_run(h5)) fields[name].push_back(value);
  }
  return s;
}

void append(std::vector<double>& to, const std::vector<double>& from) {
  to.insert(to.end(), from.begin(), from.end());
}

void add_run(std::map<std::string, ModeSummary>& by_mode, const RunEntry& entry) {
  try {
    if (!entry.listed_ok || !std::filesystem::is_regular_file(entry.path)) throw RunError("failed");
    const ModeSummary r = read_run(entry.path);
    ModeSummary& s = by_mode[r.mode];
    s.mode = r.mode;
    s.runs += r.runs;
    s.accounted += r.accounted;
    s.violations += r.violations;
    for (const auto& [name, margins] : r.violated_margins)
      append(s.violated_margins[name], margins);
    append(s.worst_tube_utilisation, r.worst_tube_utilisation);
    s.receding_horizon_runs += r.receding_horizon_runs;
    s.fallback_steps += r.fallback_steps;
    s.runs_with_fallbacks += r.runs_with_fallbacks;
    s.uncovered_steps += r.uncovered_steps;
    s.runs_with_uncovered_steps += r.runs_with_uncovered_steps;
    append(s.scp_iterations, r.scp_iterations);
    append(s.step_times_s, r.step_times_s);
    for (const auto& [game, fields] : r.games)
      for (const auto& [name, values] : fields) append(s.games[game][name], values);
  } catch (const std::exception&) {  // unreadable, incomplete or damaged: a failed run
    const std::string mode = entry.mode.empty() ? "unknown" : entry.mode;
    ModeSummary& s = by_mode[mode];
    s.mode = mode;
    ++s.runs;
    ++s.failures;
  }
}

// A JSON string literal of `text` (quotes, backslashes and control
// characters escaped).
std::string json_string(const std::string& text) {
  std::string out = "\"";
  for (const unsigned char c : text) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += static_cast<char>(c);
    } else if (c < 0x20) {
      char code[8];
      std::snprintf(code, sizeof code, "\\u%04x", c);
      out += code;
    } else {
      out += static_cast<char>(c);
    }
  }
  return out + "\"";
}

std::string number(double v, const char* fmt = "%.4g") {
  if (!std::isfinite(v)) return "null";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, fmt, v);
  return buffer;
}

// {"name": {"runs": k, "worst_margin": m}, ...} of the violated constraints.
std::string violations_json(const ModeSummary& s) {
  std::string json = "{";
  for (const auto& [name, margins] : s.violated_margins)
    json += std::string(json.size() > 1 ? ", " : "") + json_string(name) +
            ": {\"runs\": " + std::to_string(margins.size()) + ", \"worst_margin\": " +
            number(*std::min_element(margins.begin(), margins.end()), "%.17g") + "}";
  return json + "}";
}

}  // namespace

std::vector<ModeSummary> summarize_runs(const std::vector<std::string>& inputs) {
  std::vector<RunEntry> entries;
  for (const auto& input : inputs) {
    if (input.size() > 4 && input.substr(input.size() - 4) == ".csv") {
      const auto rows = read_manifest(input);
      entries.insert(entries.end(), rows.begin(), rows.end());
    } else {
      if (!std::filesystem::exists(input)) throw InputError({{input, 0, 0, "", "no such file"}});
      entries.push_back({input, true, ""});
    }
  }
  std::map<std::string, ModeSummary> by_mode;
  for (const auto& e : entries) add_run(by_mode, e);
  std::vector<ModeSummary> out;
  for (auto& [mode, s] : by_mode) {
    if (s.accounted > 0) s.violation_ci = wilson_interval(s.violations, s.accounted);
    out.push_back(s);
  }
  return out;
}

std::string format_summary_text(const std::vector<ModeSummary>& summaries) {
  std::string text;
  for (const auto& s : summaries) {
    text += "mode " + s.mode + ": " + std::to_string(s.runs) + " runs, " +
            std::to_string(s.failures) + " failed\n";
    if (s.accounted > 0) {
      text += "  constraint violations: " + std::to_string(s.violations) + " of " +
              std::to_string(s.accounted) + " (" +
              number(100.0 * s.violations / s.accounted, "%.1f") + " %, 95 % CI " +
              number(100.0 * s.violation_ci.low, "%.1f") + " .. " +
              number(100.0 * s.violation_ci.high, "%.1f") + " %)\n";
      for (const auto& [name, margins] : s.violated_margins)
        text += "    " + name + ": " + std::to_string(margins.size()) + " runs, worst margin " +
                number(*std::min_element(margins.begin(), margins.end())) + "\n";
    }
    if (s.worst_tube_utilisation.empty()) {
      text += "  tube utilisation: n/a (no tube states in these runs)\n";
    } else {
      const auto& u = s.worst_tube_utilisation;
      text += "  tube utilisation (worst per run): worst " +
              number(*std::max_element(u.begin(), u.end())) + ", median " +
              number(percentile(u, 0.5)) + "\n";
    }
    if (!s.scp_iterations.empty())
      text += "  SCP iterations: median " + number(percentile(s.scp_iterations, 0.5)) + ", p90 " +
              number(percentile(s.scp_iterations, 0.9)) + "\n";
    if (s.receding_horizon_runs > 0)
      text += "  fallbacks: " + std::to_string(s.fallback_steps) + " steps in " +
              std::to_string(s.runs_with_fallbacks) + " of " +
              std::to_string(s.receding_horizon_runs) +
              " runs; flown past the last flyable plan: " + std::to_string(s.uncovered_steps) +
              " steps in " + std::to_string(s.runs_with_uncovered_steps) + " runs\n";
    if (!s.step_times_s.empty())
      text += "  solve wall time: median " + number(percentile(s.step_times_s, 0.5)) + " s, p90 " +
              number(percentile(s.step_times_s, 0.9)) + " s\n";
    for (const auto& plugin : game_plugins())
      if (const auto it = s.games.find(plugin->key()); it != s.games.end())
        text += plugin->summary_text(it->second);
  }
  return text;
}

std::string format_summary_json(const std::vector<ModeSummary>& summaries) {
  std::string json = "{\"modes\": [";
  for (std::size_t j = 0; j < summaries.size(); ++j) {
    const ModeSummary& s = summaries[j];
    auto stat = [&](const std::vector<double>& v) {
      return "{\"median\": " + number(percentile(v, 0.5), "%.17g") +
             ", \"p90\": " + number(percentile(v, 0.9), "%.17g") + "}";
    };
    json +=
        std::string(j ? ", " : "") + "{\"mode\": " + json_string(s.mode) +
        ", \"runs\": " + std::to_string(s.runs) + ", \"failures\": " + std::to_string(s.failures) +
        ", \"accounted\": " + std::to_string(s.accounted) +
        ", \"violations\": " + std::to_string(s.violations) + ", \"violation_rate\": " +
        number(s.accounted ? double(s.violations) / s.accounted : NAN, "%.17g") +
        ", \"violation_ci95\": [" + number(s.accounted ? s.violation_ci.low : NAN, "%.17g") + ", " +
        number(s.accounted ? s.violation_ci.high : NAN, "%.17g") + "]" +
        ", \"violations_by_constraint\": " + violations_json(s) + ", \"tube_utilisation\": " +
        (s.worst_tube_utilisation.empty()
             ? std::string("null")
             : "{\"worst\": " +
                   number(*std::max_element(s.worst_tube_utilisation.begin(),
                                            s.worst_tube_utilisation.end()),
                          "%.17g") +
                   ", \"median\": " + number(percentile(s.worst_tube_utilisation, 0.5), "%.17g") +
                   "}") +
        ", \"scp_iterations\": " + stat(s.scp_iterations) +
        ", \"solve_time_s\": " + stat(s.step_times_s) + ", \"fallbacks\": " +
        (s.receding_horizon_runs > 0
             ? "{\"steps\": " + std::to_string(s.fallback_steps) +
                   ", \"runs\": " + std::to_string(s.runs_with_fallbacks) +
                   ", \"steps_beyond_flyable_plans\": " + std::to_string(s.uncovered_steps) +
                   ", \"runs_with_steps_beyond_flyable_plans\": " +
                   std::to_string(s.runs_with_uncovered_steps) + "}"
             : std::string("null"));
    // Every registered game's fields, null (or 0 runs) where no run had them.
    for (const auto& plugin : game_plugins()) {
      const auto game = s.games.find(plugin->key());
      for (const SummaryField& field : plugin->summary_fields()) {
        std::vector<double> values;
        if (game != s.games.end())
          if (const auto it = game->second.find(field.name); it != game->second.end())
            values = it->second;
        json += ", " + json_string(field.name) + ": " +
                (field.kind == SummaryField::Kind::kCount ? std::to_string(values.size())
                                                          : stat(values));
      }
    }
    json += "}";
  }
  return json + "]}\n";
}

}  // namespace wolf
