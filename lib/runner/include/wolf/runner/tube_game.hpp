#pragma once
// What WOLF's tubes (tube/robust_game.hpp) are built for in a scenario: the
// agents it tracks and the control uncertainty it plans for.
#include "wolf/runner/build_agents.hpp"
#include "wolf/scenario/scenario.hpp"
#include "wolf/tube/robust_game.hpp"

namespace wolf {

// Throws InputError, located, for agents WOLF cannot track (linear models,
// a double integrator without a control bound), alpha_max dt beyond the
// tube's RK4 step, or a control uncertainty of 1 or more.
TubeInputs tube_inputs(const ScenarioSpec& scenario, const BuiltScenario& built,
                       const ConfigSpec& config);

}  // namespace wolf
