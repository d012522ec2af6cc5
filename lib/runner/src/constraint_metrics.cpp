#include "wolf/runner/constraint_metrics.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace wolf {

std::vector<ConstraintAccount> account_constraints(const Game& game, const TruthResult& truth,
                                                   const GameTruthStates& states) {
  std::vector<ConstraintAccount> accounts;
  const Eigen::Index K = truth.t_s.size();
  for (const Constraint& con : game.constraints) {
    ConstraintAccount a;
    a.name = con.name;
    a.first_violation_s = NAN;
    Eigen::VectorXd c(con.function->dim());
    auto value_at = [&](Eigen::Index k) {
      con.function->value(truth.t_s(k), truth_stage(game.layout, truth, k), c);
      return c.maxCoeff();
    };
    auto note = [&](double worst_value, double t) {
      if (worst_value > 0.0 && !a.violated) {
        a.violated = true;
        a.first_violation_s = t;
      }
    };
    if (con.timing == Constraint::Timing::kIntegral) {
      const std::optional<Eigen::VectorXd> spent = states.spent_history(con.name, truth);
      if (!spent)
        throw std::logic_error("integral constraint " + con.name +
                               " has no truth state integrating it");
      double worst = -con.integral_bound;
      for (Eigen::Index k = 1; k < K; ++k) {
        const double excess = (*spent)(k) - (*spent)(0) - con.integral_bound;
        worst = std::max(worst, excess);
        note(excess, truth.t_s(k));
      }
      a.worst_margin = -worst;
    } else if (con.timing == Constraint::Timing::kTerminal) {
      const double v = value_at(K - 1);
      a.worst_margin = -v;
      note(v, truth.t_s(K - 1));
    } else {
      double worst = -INFINITY;
      for (Eigen::Index k = 0; k < K; ++k) {
        const double v = value_at(k);
        worst = std::max(worst, v);
        note(v, truth.t_s(k));
      }
      a.worst_margin = -worst;
    }
    accounts.push_back(a);
  }
  return accounts;
}

std::string write_constraint_metrics(Hdf5Writer& h5,
                                     const std::vector<ConstraintAccount>& accounts) {
  Eigen::MatrixXd table(static_cast<Eigen::Index>(accounts.size()), 3);
  std::vector<std::string> names;
  std::string summary;
  for (std::size_t j = 0; j < accounts.size(); ++j) {
    const ConstraintAccount& a = accounts[j];
    table.row(static_cast<Eigen::Index>(j)) << a.worst_margin, a.violated ? 1.0 : 0.0,
        a.first_violation_s;
    names.push_back(a.name);
    char line[256];
    if (a.violated) {
      std::snprintf(line, sizeof line,
                    "constraint %s: VIOLATED from t = %.1f s (worst margin %.4g)\n", a.name.c_str(),
                    a.first_violation_s, a.worst_margin);
    } else {
      std::snprintf(line, sizeof line, "constraint %s: satisfied (worst margin %.4g)\n",
                    a.name.c_str(), a.worst_margin);
    }
    summary += line;
  }
  h5.write_matrix("/metrics/constraints", table);
  h5.set_attribute("/metrics/constraints", "columns",
                   std::vector<std::string>{"worst_margin", "violated", "first_violation_s"});
  h5.set_attribute("/metrics/constraints", "constraints", names);
  return summary;
}

}  // namespace wolf
