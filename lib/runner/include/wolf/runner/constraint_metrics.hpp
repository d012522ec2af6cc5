#pragma once
// Constraint accounting on the truth trajectory, for every game mode: for
// each game constraint its worst margin over the run (positive = satisfied),
// whether and when it was first violated. Path constraints are checked at
// every truth sample (output.dt_s, between the planning knots too); integral
// constraints on the trapezoidal integral of their rate over the truth
// samples; terminal constraints at the final sample.
#include <string>
#include <vector>

#include "wolf/game/game.hpp"
#include "wolf/io/hdf5_file.hpp"
#include "wolf/sim/truth_simulator.hpp"

namespace wolf {

struct ConstraintAccount {
  std::string name;
  double worst_margin = 0.0;
  bool violated = false;
  double first_violation_s = 0.0;  // NaN when never violated
};

std::vector<ConstraintAccount> account_constraints(const Game& game, const TruthResult& truth);

// Writes /metrics/constraints and returns summary lines.
std::string write_constraint_metrics(Hdf5Writer& h5,
                                     const std::vector<ConstraintAccount>& accounts);

}  // namespace wolf
