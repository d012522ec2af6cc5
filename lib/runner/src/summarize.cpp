#include "wolf/runner/summarize.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "wolf/core/error.hpp"
#include "wolf/io/hdf5_file.hpp"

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
  while (std::getline(in, line)) {
    std::vector<std::string> fields;
    std::stringstream ss(line);
    for (std::string f; std::getline(ss, f, ',');) fields.push_back(f);
    if (fields.size() < 5) continue;
    entries.push_back({fields[4], fields[3] == "ok", fields[2]});
  }
  return entries;
}

double mean(const Eigen::MatrixXd& v) {
  return v.size() ? v.mean() : NAN;
}

void add_run(std::map<std::string, ModeSummary>& by_mode, const RunEntry& entry) {
  std::string mode = entry.mode;
  try {
    if (!entry.listed_ok || !std::filesystem::exists(entry.path)) throw RunError("failed");
    const Hdf5Reader h5(entry.path);
    if (h5.int_attribute("/", "complete") != 1) throw RunError("incomplete");
    mode = h5.string_attribute("/", "mode");
    ModeSummary& s = by_mode[mode];
    s.mode = mode;
    ++s.runs;
    if (h5.exists("/metrics/constraints")) {
      ++s.accounted;
      const Eigen::MatrixXd table = h5.read_matrix("/metrics/constraints");
      if (table.rows() > 0 && table.col(1).maxCoeff() > 0.0) ++s.violations;
    }
    if (h5.exists("/metrics/tube/worst_utilisation"))
      s.worst_tube_utilisation.push_back(
          h5.read_matrix("/metrics/tube/worst_utilisation").maxCoeff());
    if (h5.exists("/solver/steps")) {
      const Eigen::MatrixXd steps = h5.read_matrix("/solver/steps");
      for (Eigen::Index k = 0; k < steps.rows(); ++k) {
        s.scp_iterations.push_back(steps(k, 1));
        s.step_times_s.push_back(steps(k, 3));
      }
    } else if (h5.exists("/solver/summary")) {
      s.scp_iterations.push_back(
          static_cast<double>(h5.int_attribute("/solver/summary", "iterations")));
      s.step_times_s.push_back(h5.double_attribute("/solver/summary", "total_time_s"));
    }
    if (h5.exists("/metrics/jamming/sinr_dB") &&
        h5.read_matrix("/metrics/jamming/sinr_dB").size()) {
      const Eigen::MatrixXd sinr = h5.read_matrix("/metrics/jamming/sinr_dB");
      s.sinr_min_dB.push_back(sinr.minCoeff());
      s.sinr_mean_dB.push_back(mean(sinr));
      const Eigen::MatrixXd p = h5.read_matrix("/metrics/jamming/p_det");
      s.final_p_det.push_back(p(p.rows() - 1, 0));
    }
    if (h5.exists("/metrics/sun_blocking/state_of_charge") &&
        h5.read_matrix("/metrics/sun_blocking/state_of_charge").size()) {
      const Eigen::MatrixXd soc = h5.read_matrix("/metrics/sun_blocking/state_of_charge");
      s.final_soc.push_back(soc(soc.rows() - 1, 0));
      s.mean_panel_gain.push_back(mean(h5.read_matrix("/metrics/sun_blocking/panel_gain")));
      const double t = h5.double_attribute("/metrics/sun_blocking", "safe_mode_time_s");
      if (std::isfinite(t)) {
        ++s.safe_mode_runs;
        s.safe_mode_time_s.push_back(t);
      }
    }
  } catch (const RunError&) {
    ModeSummary& s = by_mode[mode.empty() ? "unknown" : mode];
    s.mode = mode.empty() ? "unknown" : mode;
    ++s.runs;
    ++s.failures;
  }
}

std::string number(double v, const char* fmt = "%.4g") {
  if (!std::isfinite(v)) return "null";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, fmt, v);
  return buffer;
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
    if (!s.step_times_s.empty())
      text += "  solve wall time: median " + number(percentile(s.step_times_s, 0.5)) + " s, p90 " +
              number(percentile(s.step_times_s, 0.9)) + " s\n";
    if (!s.sinr_min_dB.empty())
      text += "  jamming: SINR min " + number(percentile(s.sinr_min_dB, 0.5)) + " dB, mean " +
              number(percentile(s.sinr_mean_dB, 0.5)) + " dB, final P_det " +
              number(percentile(s.final_p_det, 0.5)) + " (medians over runs)\n";
    if (!s.final_soc.empty())
      text += "  sun-blocking: safe mode in " + std::to_string(s.safe_mode_runs) +
              " runs (median " + number(percentile(s.safe_mode_time_s, 0.5)) +
              " s), final state of charge " + number(percentile(s.final_soc, 0.5)) +
              ", panel gain " + number(percentile(s.mean_panel_gain, 0.5)) +
              " (medians over runs)\n";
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
        std::string(j ? ", " : "") + "{\"mode\": \"" + s.mode +
        "\", \"runs\": " + std::to_string(s.runs) +
        ", \"failures\": " + std::to_string(s.failures) +
        ", \"accounted\": " + std::to_string(s.accounted) +
        ", \"violations\": " + std::to_string(s.violations) + ", \"violation_rate\": " +
        number(s.accounted ? double(s.violations) / s.accounted : NAN, "%.17g") +
        ", \"violation_ci95\": [" + number(s.accounted ? s.violation_ci.low : NAN, "%.17g") + ", " +
        number(s.accounted ? s.violation_ci.high : NAN, "%.17g") + "]" +
        ", \"tube_utilisation\": " +
        (s.worst_tube_utilisation.empty()
             ? std::string("null")
             : "{\"worst\": " +
                   number(*std::max_element(s.worst_tube_utilisation.begin(),
                                            s.worst_tube_utilisation.end()),
                          "%.17g") +
                   ", \"median\": " + number(percentile(s.worst_tube_utilisation, 0.5), "%.17g") +
                   "}") +
        ", \"scp_iterations\": " + stat(s.scp_iterations) +
        ", \"solve_time_s\": " + stat(s.step_times_s) +
        ", \"sinr_min_dB\": " + stat(s.sinr_min_dB) +
        ", \"sinr_mean_dB\": " + stat(s.sinr_mean_dB) +
        ", \"final_p_det\": " + stat(s.final_p_det) +
        ", \"safe_mode_runs\": " + std::to_string(s.safe_mode_runs) +
        ", \"safe_mode_time_s\": " + stat(s.safe_mode_time_s) +
        ", \"final_state_of_charge\": " + stat(s.final_soc) +
        ", \"panel_gain\": " + stat(s.mean_panel_gain) + "}";
  }
  return json + "]}\n";
}

}  // namespace wolf
