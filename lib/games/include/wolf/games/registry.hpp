#pragma once
// The games WOLF plays (lib/games/CMakeLists.txt lists them), in the order of
// that list: the loader reads their sections, `wolf summarize` their fields.
#include <memory>
#include <vector>

#include "wolf/games/game_plugin.hpp"

namespace wolf {

const std::vector<std::unique_ptr<const GamePlugin>>& game_plugins();

}  // namespace wolf
