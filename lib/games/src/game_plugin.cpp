#include "wolf/games/game_plugin.hpp"

#include <cmath>
#include <cstdio>

#include "wolf/core/error.hpp"
#include "wolf/core/statistics.hpp"

namespace wolf {

int spacecraft_index(MapReader& r, const std::string& key, const std::vector<AgentInfo>& agents) {
  const std::string name = r.string(key);
  for (std::size_t i = 0; i < agents.size(); ++i) {
    if (agents[i].name != name) continue;
    if (!agents[i].spacecraft) r.error(key, "agent '" + name + "' is not a spacecraft");
    return static_cast<int>(i);
  }
  if (!name.empty()) r.error(key, "no agent named '" + name + "'");
  return -1;
}

std::pair<int, int> distinct_spacecraft(MapReader& r, const std::string& first,
                                        const std::string& second,
                                        const std::vector<AgentInfo>& agents) {
  const int a = spacecraft_index(r, first, agents);
  const int b = spacecraft_index(r, second, agents);
  if (a >= 0 && a == b) r.error(second, "must differ from the " + first);
  return {a, b};
}

Eigen::Vector3d unit_vector(MapReader& r, const std::string& key, const Eigen::Vector3d& fallback) {
  const Eigen::VectorXd v = r.optional_vector(key, 3).value_or(fallback);
  if (!(v.norm() > 0.0)) {
    r.error(key, "must be a non-zero vector");
    return fallback;
  }
  return v.normalized();
}

Eigen::VectorXd read_series(const Hdf5Reader& h5, const std::string& path) {
  const Eigen::MatrixXd m = h5.read_matrix(path);
  if (m.rows() < 1 || m.cols() < 1)
    throw RunError(path + " is damaged: " + std::to_string(m.rows()) + " x " +
                   std::to_string(m.cols()));
  return m.col(0);
}

double time_where(const Eigen::VectorXd& t_s, const std::vector<bool>& on) {
  double total = 0.0;
  for (Eigen::Index k = 0; k + 1 < t_s.size(); ++k)
    if (on[static_cast<std::size_t>(k)]) total += t_s(k + 1) - t_s(k);
  return total;
}

std::vector<double> switch_times(const Eigen::VectorXd& t_s, const std::vector<bool>& on, bool to) {
  std::vector<double> times;
  for (Eigen::Index k = 1; k < t_s.size(); ++k)
    if (on[static_cast<std::size_t>(k)] == to && on[static_cast<std::size_t>(k - 1)] != to)
      times.push_back(t_s(k));
  return times;
}

double mean_where(const Eigen::VectorXd& t_s, const Eigen::VectorXd& value,
                  const std::vector<bool>& on) {
  double sum = 0.0, time = 0.0;
  for (Eigen::Index k = 0; k + 1 < t_s.size(); ++k)
    if (on[static_cast<std::size_t>(k)]) {
      sum += value(k) * (t_s(k + 1) - t_s(k));
      time += t_s(k + 1) - t_s(k);
    }
  return time > 0.0 ? sum / time : NAN;
}

std::string times_text(const std::vector<double>& times_s) {
  if (times_s.empty()) return "none";
  std::string text;
  for (const double t : times_s) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%s%.0f", text.empty() ? "" : ", ", t);
    text += buffer;
  }
  return text + " s";
}

std::string median_text(const CampaignFields& fields, const std::string& name) {
  const auto it = fields.find(name);
  const double v = it == fields.end() ? NAN : percentile(it->second, 0.5);
  if (!std::isfinite(v)) return "null";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.4g", v);
  return buffer;
}

}  // namespace wolf
