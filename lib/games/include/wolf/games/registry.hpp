#pragma once
// The games and constraint types WOLF plays, each registered by its folder's
// register_<folder>(PluginRegistry&) (lib/games/CMakeLists.txt lists the
// folders), in the order of that list: the loader reads their sections in
// that order, `wolf summarize` prints their fields in it.
#include <memory>
#include <vector>

#include "wolf/games/game_plugin.hpp"

namespace wolf {

class PluginRegistry {
 public:
  void add(std::unique_ptr<const GamePlugin> game) { games_.push_back(std::move(game)); }
  void add(std::unique_ptr<const ConstraintPlugin> type) {
    constraints_.push_back(std::move(type));
  }
  const std::vector<std::unique_ptr<const GamePlugin>>& games() const { return games_; }
  const std::vector<std::unique_ptr<const ConstraintPlugin>>& constraints() const {
    return constraints_;
  }

 private:
  std::vector<std::unique_ptr<const GamePlugin>> games_;
  std::vector<std::unique_ptr<const ConstraintPlugin>> constraints_;
};

const PluginRegistry& plugins();
inline const std::vector<std::unique_ptr<const GamePlugin>>& game_plugins() {
  return plugins().games();
}
inline const std::vector<std::unique_ptr<const ConstraintPlugin>>& constraint_plugins() {
  return plugins().constraints();
}

}  // namespace wolf
