#include "wolf/runner/constraint_metrics.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "wolf/runner/output_schema.hpp"

namespace wolf {
namespace {

constexpr double kActuatorTolerance = 1e-9;

// The account of a constraint whose value (<= 0 to hold) at time t is
// values[k]: worst margin, and the first violation beyond the tolerance.
ConstraintAccount account(const std::string& name, const Eigen::VectorXd& t_s,
                          const std::vector<double>& values, const std::vector<Eigen::Index>& at,
                          double tolerance) {
  ConstraintAccount a;
  a.name = name;
  a.first_violation_s = NAN;
  a.tolerance = tolerance;
  double worst = -INFINITY;
  for (std::size_t j = 0; j < values.size(); ++j) {
    worst = std::max(worst, values[j]);
    if (values[j] > tolerance && !a.violated) {
      a.violated = true;
      a.first_violation_s = t_s(at[j]);
    }
  }
  a.worst_margin = -worst;
  return a;
}

// 10 (rtol |scale| + atol): the truth integrator's accuracy on a value of
// size `scale`.
double integration_tolerance(double scale, const IntegratorSettings& s) {
  return 10.0 * (s.rtol * std::abs(scale) + s.atol);
}

}  // namespace

std::vector<ConstraintAccount> account_constraints(const Game& game, const TruthResult& truth,
                                                   const GameTruthStates& states,
                                                   const IntegratorSettings& integrator) {
  std::vector<ConstraintAccount> accounts;
  const Eigen::Index K = truth.t_s.size();
  for (const Constraint& con : game.constraints) {
    Eigen::VectorXd c(con.function->dim());
    std::vector<double> values;
    std::vector<Eigen::Index> at;
    double scale = 0.0;
    auto add = [&](Eigen::Index k, double v, double size) {
      values.push_back(v);
      at.push_back(k);
      scale = std::max(scale, size);
    };
    if (con.timing == Constraint::Timing::kIntegral) {
      const std::optional<Eigen::VectorXd> spent = states.spent_history(con, truth);
      if (!spent)
        throw std::logic_error("integral constraint " + con.name +
                               " has no truth state integrating it");
      for (Eigen::Index k = 1; k < K; ++k) {
        const double used = (*spent)(k) - (*spent)(0);
        add(k, used - con.integral_bound, std::abs((*spent)(k)));
      }
    } else {
      const Eigen::Index first = con.timing == Constraint::Timing::kTerminal ? K - 1 : 0;
      for (Eigen::Index k = first; k < K; ++k) {
        con.function->value(truth.t_s(k), truth_stage(game.layout, truth, k), c);
        add(k, c.maxCoeff(), c.cwiseAbs().maxCoeff());
      }
    }
    accounts.push_back(
        account(con.name, truth.t_s, values, at, integration_tolerance(scale, integrator)));
  }
  return accounts;
}

std::vector<ConstraintAccount> account_actuators(const BuiltScenario& built,
                                                 const TruthResult& truth, double cone_tolerance) {
  std::vector<ConstraintAccount> accounts;
  const Eigen::Index K = truth.t_s.size();
  for (std::size_t i = 0; i < built.agents.size(); ++i) {
    const AgentTrajectory& a = truth.agents[i];
    for (const InputLimit& l : built.agents[i].actuator_limits) {
      std::vector<double> values;
      std::vector<Eigen::Index> at;
      for (Eigen::Index k = 0; k < K; ++k) {
        const Eigen::VectorXd input = (a.u.row(k) + a.d.row(k)).segment(l.offset, l.size);
        values.push_back(input.stableNorm() - l.max);
        at.push_back(k);
      }
      // A plan meets |u|^2 <= max^2 to about the subproblem's tolerance: |u|
      // to cone_tolerance / (2 max), ten times that as for the integrator.
      accounts.push_back(
          account(l.name + "_bound_" + built.agents[i].name, truth.t_s, values, at,
                  kActuatorTolerance * l.max + 10.0 * cone_tolerance / (2.0 * l.max)));
    }
  }
  return accounts;
}

std::string write_constraint_metrics(Hdf5Writer& h5,
                                     const std::vector<ConstraintAccount>& accounts) {
  Eigen::MatrixXd table(static_cast<Eigen::Index>(accounts.size()), 4);
  std::vector<std::string> names;
  std::string summary;
  for (std::size_t j = 0; j < accounts.size(); ++j) {
    const ConstraintAccount& a = accounts[j];
    table.row(static_cast<Eigen::Index>(j)) << a.worst_margin, a.violated ? 1.0 : 0.0,
        a.first_violation_s, a.tolerance;
    names.push_back(a.name);
    char line[256];
    if (a.violated) {
      std::snprintf(line, sizeof line,
                    "constraint %s: VIOLATED from t = %.1f s (worst margin %.4g, beyond the "
                    "tolerance %.2g)\n",
                    a.name.c_str(), a.first_violation_s, a.worst_margin, a.tolerance);
    } else {
      std::snprintf(line, sizeof line,
                    "constraint %s: satisfied (worst margin %.4g, tolerance %.2g)\n",
                    a.name.c_str(), a.worst_margin, a.tolerance);
    }
    summary += line;
  }
  h5.write_matrix(output_path::kConstraints, table);
  h5.set_attribute(
      output_path::kConstraints, "columns",
      std::vector<std::string>{"worst_margin", "violated", "first_violation_s", "tolerance"});
  h5.set_attribute(output_path::kConstraints, "constraints", names);
  return summary;
}

}  // namespace wolf
