#pragma once
// The keep-out as a constraint type (game_plugin.hpp): entries of
// `game.constraints` with `type: keep_out`, each a shared constraint
// r_min - |p_a - p_b| <= 0 between two agents' positions, with its Hessian
// bound and inter-knot curvature for WOLF's tightening, and the accumulator
// bound that game.continuous_time_depth_m asks of it.
#include "wolf/games/game_plugin.hpp"
#include "wolf/games/keep_out/constraint.hpp"
#include "wolf/games/registry.hpp"

namespace wolf {

void register_keep_out(PluginRegistry& registry);

}  // namespace wolf
