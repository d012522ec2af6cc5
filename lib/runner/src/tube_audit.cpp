#include "wolf/runner/tube_audit.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "wolf/core/statistics.hpp"
#include "wolf/dynamics/spacecraft_model.hpp"
#include "wolf/runner/output_schema.hpp"

namespace wolf {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// A ratio counts as exceeded beyond this rounding margin.
constexpr double kExceeded = 1.0 + 1e-9;

double ratio(double error, double bound) {
  return error <= 0.0 ? 0.0 : error / bound;
}

}  // namespace

const char* TubeAudit::bound_name(int b) {
  static const char* names[kBounds] = {"sliding", "position", "attitude", "rate", "correction"};
  return names[b];
}

void TubeAudit::add_segment(const std::vector<std::unique_ptr<SlidingModeController>>& controllers,
                            const std::vector<std::unique_ptr<PlanTubeReference>>& references,
                            const std::vector<std::shared_ptr<const TubeModel>>& models,
                            const TruthResult& segment, const GameTruthStates& states) {
  const auto agents = static_cast<Eigen::Index>(controllers.size());
  const Eigen::Index K = segment.t_s.size();
  Eigen::MatrixXd r = Eigen::MatrixXd::Zero(K, agents * kBounds);
  for (Eigen::Index i = 0; i < agents; ++i) {
    const auto a = static_cast<std::size_t>(i);
    const SlidingModeController& c = *controllers[a];
    const TubeBounds& bounds = models[a]->bounds();
    const SlidingPairs& pairs = bounds.sliding_pairs();
    const int n = bounds.state_dim(), m = bounds.control_dim(), q = pairs.size();
    Eigen::VectorXd s(q), phi(q), error(n), u_star(m), gamma(n + m), du(m);
    // Pairs whose position error the attitude bound covers (as a norm)
    // rather than its own position bound.
    std::vector<bool> in_attitude_bound(static_cast<std::size_t>(q), false);
    if (bounds.attitude_bound_index() >= 0)
      for (int j : bounds.attitude_pairs()) in_attitude_bound[static_cast<std::size_t>(j)] = true;
    for (Eigen::Index k = 0; k < K; ++k) {
      const double t = segment.t_s(k);
      auto row = r.row(k).segment(i * kBounds, kBounds);
      if (const auto off = states.shutdown_time(static_cast<int>(i)); off && t >= *off) {
        row.setConstant(kNaN);
        continue;
      }
      const Eigen::VectorXd x = segment.agents[a].x.row(k).transpose();
      // The truth records the input at a segment's end as its left limit
      // (the plan's last knot), as the law computed it.
      const double t_input = k + 1 == K && K > 1 ? std::nextafter(t, segment.t_s(0)) : t;
      c.sliding_state(t_input, x, s, phi);
      c.tracking_error(t_input, x, error, u_star);
      const Eigen::VectorXd z = references[a]->tube_state(t_input);
      bounds.deviation(z, u_star, gamma);
      bounds.correction(z, du);
      for (int j = 0; j < q; ++j) {
        row(0) = std::max(row(0), ratio(std::abs(s(j)), phi(j)));
        const int p = pairs.position[j], v = pairs.velocity[j];
        if (!in_attitude_bound[static_cast<std::size_t>(j)])
          row(1) = std::max(row(1), ratio(std::abs(error(p)), gamma(p)));
        row(3) = std::max(row(3), ratio(std::abs(error(v)), gamma(v)));
      }
      if (const int g = bounds.attitude_bound_index(); g >= 0) {
        double e2 = 0.0;
        for (int j : bounds.attitude_pairs())
          e2 += error(pairs.position[j]) * error(pairs.position[j]);
        row(2) = ratio(std::sqrt(e2), z(g));
      } else {
        row(2) = kNaN;
      }
      const Eigen::VectorXd applied = segment.agents[a].u.row(k).transpose();
      for (int j = 0; j < m; ++j)
        row(4) = std::max(row(4), ratio(std::abs(applied(j) - u_star(j)), du(j)));
    }
  }
  if (worst_.size() == 0) {
    worst_ = Eigen::VectorXd::Zero(agents * kBounds);
    for (const auto& model : models)
      has_attitude_.push_back(model->bounds().attitude_bound_index() >= 0);
  }
  for (Eigen::Index col = 0; col < r.cols(); ++col)
    for (Eigen::Index k = 0; k < K; ++k)
      if (!std::isnan(r(k, col))) worst_(col) = std::max(worst_(col), r(k, col));
  if (ratios_.rows() == 0) {
    ratios_ = r;
    return;
  }
  // The segment's first sample replaces the previous one's last (inputs are
  // right-continuous: the new plan's value from then on), as in the truth.
  const Eigen::Index K0 = ratios_.rows() - 1;
  ratios_.conservativeResize(K0 + K, Eigen::NoChange);
  ratios_.bottomRows(K) = r;
}

std::string TubeAudit::write(Hdf5Writer& h5, const TruthResult& truth,
                             double rate_bound_rad_s) const {
  std::vector<std::string> names, columns;
  for (const auto& a : built_.agents) {
    names.push_back(a.name);
    for (int b = 0; b < kBounds; ++b) columns.push_back(a.name + "." + bound_name(b));
  }
  const auto agents = static_cast<Eigen::Index>(names.size());
  h5.create_group(output_path::kTube);
  h5.write_matrix(output_path::kBoundRatios, ratios_);
  h5.set_attribute(output_path::kBoundRatios, "columns", columns);
  h5.set_attribute(output_path::kBoundRatios, "description",
                   std::string("per agent, the true error over each bound the tightening "
                               "assumed (> 1: the bound was left); NaN where an agent has no such "
                               "bound or is disabled"));
  h5.write_matrix(output_path::kWorstBoundRatios, worst_.transpose());
  h5.set_attribute(output_path::kWorstBoundRatios, "columns", columns);
  // The boundary layer's column alone, as the tube utilisation.
  Eigen::MatrixXd utilisation(ratios_.rows(), agents);
  Eigen::VectorXd worst_utilisation(agents);
  for (Eigen::Index i = 0; i < agents; ++i) {
    utilisation.col(i) = ratios_.col(i * kBounds);
    worst_utilisation(i) = worst_(i * kBounds);
  }
  h5.write_matrix(output_path::kUtilisation, utilisation);
  h5.set_attribute(output_path::kUtilisation, "columns", names);
  h5.set_attribute(output_path::kUtilisation, "description",
                   std::string("max over sliding pairs of |s_j| / Phi_j: the true error's "
                               "distance to the tube boundary (1 = on it); NaN once disabled"));
  h5.write_matrix(output_path::kWorstUtilisation, worst_utilisation.transpose());
  h5.set_attribute(output_path::kWorstUtilisation, "columns", names);
  h5.set_attribute(output_path::kTube, "worst_utilisation",
                   agents ? worst_utilisation.maxCoeff() : 0.0);

  std::string summary = "tube utilisation (worst, median over the samples):";
  for (Eigen::Index i = 0; i < agents; ++i) {
    std::vector<double> v;
    for (Eigen::Index k = 0; k < utilisation.rows(); ++k)
      if (!std::isnan(utilisation(k, i))) v.push_back(utilisation(k, i));
    char part[160];
    std::snprintf(part, sizeof part, " %s %.3f, %.3f;", names[static_cast<std::size_t>(i)].c_str(),
                  worst_utilisation(i), v.empty() ? 0.0 : percentile(v, 0.5));
    summary += part;
  }
  summary.back() = '\n';
  summary += "tube audit (worst true error over each assumed bound):";
  std::string exceeded;
  for (Eigen::Index i = 0; i < agents; ++i) {
    summary += " " + names[static_cast<std::size_t>(i)];
    for (int b = 0; b < kBounds; ++b) {
      const double w = worst_(i * kBounds + b);
      if (b == 2 && !has_attitude_[static_cast<std::size_t>(i)]) continue;
      char part[64];
      std::snprintf(part, sizeof part, " %s %.3f", bound_name(b), w);
      summary += part;
      if (w > kExceeded) exceeded += " " + names[static_cast<std::size_t>(i)] + "." + bound_name(b);
    }
    summary += ";";
  }
  summary.back() = '\n';
  if (!exceeded.empty()) summary += "  EXCEEDED (the truth left these bounds):" + exceeded + "\n";
  // The correction bound covers body rates up to wolf.rate_bound_rad_s.
  double rate = 0.0;
  for (std::size_t i = 0; i < built_.agents.size(); ++i)
    if (built_.agents[i].kind == ModelKind::kSpacecraft)
      rate = std::max(
          rate, truth.agents[i].x.middleCols(spacecraft::kBodyRate, 3).rowwise().norm().maxCoeff());
  h5.set_attribute(output_path::kTube, "largest_body_rate_rad_s", rate);
  h5.set_attribute(output_path::kTube, "rate_bound_rad_s", rate_bound_rad_s);
  if (rate > rate_bound_rad_s) {
    char line[200];
    std::snprintf(line, sizeof line,
                  "  warning: a body rate of %.3f rad/s exceeds wolf.rate_bound_rad_s = %.3f: the "
                  "correction bound did not cover it\n",
                  rate, rate_bound_rad_s);
    summary += line;
  }
  return summary;
}

}  // namespace wolf
