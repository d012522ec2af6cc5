#pragma once
// Turns a validated scenario with a `game` section into a FALCON game:
// players from the built agents (models, initial states, hard convex bounds,
// trust-region scales) and their quadratic costs; the game sections add
// their terms after (game_run.hpp).
#include <functional>
#include <vector>

#include "wolf/game/game.hpp"
#include "wolf/runner/build_agents.hpp"
#include "wolf/scenario/scenario.hpp"

namespace wolf {

// |sigma_BN| <= kPlannedMrpBound while planning (rotations up to 253 deg from
// N): planning does not switch MRP sets, and a plan held at |sigma| <= 1
// cannot carry a spinning body through 180 deg (its steps turn infeasible)
// while the truth switches there; the singularity is at 360 deg.
inline constexpr double kPlannedMrpBound = 2.0;

// Applied to the players before the joint layout is built: WOLF appends the
// tube states and controls to every player (runner/tube_game.hpp). The
// scenario's quadratic costs keep reading the players' own states.
using PlayerAugmentation = std::function<void(std::vector<Player>& players)>;

// Throws InputError when the scenario cannot be played as a game (no game
// section, a player without cost, scripted schedules).
Game build_game(const ScenarioSpec& spec, const BuiltScenario& built,
                const PlayerAugmentation& augment = {});

}  // namespace wolf
