#pragma once
// Constraint accounting on the truth trajectory, for every game mode: for
// each game constraint its worst margin over the run (positive = satisfied),
// whether and when it was first violated. Path constraints are checked at
// every truth sample (output.dt_s, between the planning knots too); integral
// constraints on the truth state that integrates their rate (CVODE, to its
// tolerances: a quadrature of the samples would miss the rate's jumps at
// the control breakpoints); terminal constraints at the final sample.
#include <string>
#include <vector>

#include "wolf/game/game.hpp"
#include "wolf/games/truth_states.hpp"
#include "wolf/io/hdf5_file.hpp"
#include "wolf/runner/build_agents.hpp"
#include "wolf/sim/truth_simulator.hpp"

namespace wolf {

// A violation counts only beyond `tolerance`, the numerical accuracy of the
// margin: for path and integral constraints 10 (rtol |c| + atol) of the
// truth integrator (CVODE's local error control on the states and on the
// integrating truth state), for actuator limits 1e-9 of the limit (rounding
// of the controller's arithmetic) plus what the planner's hard cone |u|^2 <=
// max^2, met to about the subproblem's tolerance, leaves: 10 cone_tolerance /
// (2 max).
// The raw worst margin is kept.
struct ConstraintAccount {
  std::string name;
  double worst_margin = 0.0;
  bool violated = false;
  double first_violation_s = 0.0;  // NaN when never violated
  double tolerance = 0.0;
};

// Throws std::logic_error for an integral constraint no truth state integrates.
std::vector<ConstraintAccount> account_constraints(const Game& game, const TruthResult& truth,
                                                   const GameTruthStates& states,
                                                   const IntegratorSettings& integrator);

// Each agent's actuator limits on the input its plant was asked for, u + d
// (the law's output plus the disturbance, before any saturation): rows
// `<limit>_bound_<agent>` (thrust, torque, accel), margin limit - |u + d|.
std::vector<ConstraintAccount> account_actuators(const BuiltScenario& built,
                                                 const TruthResult& truth, double cone_tolerance);

// Writes /metrics/constraints and returns summary lines.
std::string write_constraint_metrics(Hdf5Writer& h5,
                                     const std::vector<ConstraintAccount>& accounts);

}  // namespace wolf
