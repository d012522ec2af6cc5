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

// Throws InputError when the scenario cannot be played as a game (no game
// section, a player without cost, scripted schedules).
Game build_game(const ScenarioSpec& spec, const BuiltScenario& built,
                const PlayerAugmentation& augment = {});

}  // namespace wolf
