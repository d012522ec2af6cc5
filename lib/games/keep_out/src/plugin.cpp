#include "wolf/games/keep_out/plugin.hpp"

#include <algorithm>

namespace wolf {
namespace {

struct KeepOutSection final : GameSection {
  int player_a = -1, player_b = -1;
  std::string name;  // keep_out_<a>_<b>
  int position_dim = 0;
  double radius_m = 0.0;
  bool continuous_time = true;
  // From game.continuous_time_depth_m: the bound on each interval's
  // accumulator increment that keeps a dip between knots that shallow.
  std::optional<double> accumulator_eps;

  std::unique_ptr<GameInstance> build(const GameContext& context) const override;
};

class KeepOutInstance final : public GameInstance {
 public:
  KeepOutInstance(const KeepOutSection& section, const JointLayout& layout)
      : section_(section), layout_(layout) {}

  void add_terms(Game& game) const override {
    const KeepOutSection& k = section_;
    Constraint c;
    c.name = k.name;
    // Both models a keep-out accepts start their state with the position.
    c.function = std::make_shared<KeepOutConstraint>(layout_, k.player_a, 0, k.player_b, 0,
                                                     k.position_dim, k.radius_m);
    c.continuous_time = k.continuous_time;
    // Valid while the players stay half a radius apart (docs/method.md).
    c.curvature.hessian_bound = keep_out_hessian_bound(0.5 * k.radius_m);
    c.curvature.relative_position_of = std::make_pair(k.player_a, k.player_b);
    game.constraints.push_back(std::move(c));
    if (k.accumulator_eps)
      game.continuous_time_eps = std::min(game.continuous_time_eps, *k.accumulator_eps);
  }

 private:
  KeepOutSection section_;
  JointLayout layout_;
};

std::unique_ptr<GameInstance> KeepOutSection::build(const GameContext& context) const {
  return std::make_unique<KeepOutInstance>(*this, context.layout);
}

class KeepOutPlugin final : public ConstraintPlugin {
 public:
  std::string type() const override { return "keep_out"; }

  std::shared_ptr<const GameSection> read(MapReader c,
                                          const SectionContext& context) const override {
    const std::vector<AgentInfo>& agents = context.agents;
    auto k = std::make_shared<KeepOutSection>();
    const auto players = c.sequence("players");
    if (players.size() != 2) {
      c.error("players", "expected two agent names");
    } else {
      int index[2] = {-1, -1};
      for (int j = 0; j < 2; ++j) {
        const std::string name = players[j].first.scalar();
        for (std::size_t i = 0; i < agents.size(); ++i)
          if (agents[i].name == name) index[j] = static_cast<int>(i);
        if (index[j] < 0) {
          c.diagnostics().add(players[j].first, players[j].second, "no agent named '" + name + "'");
        } else if (agents[index[j]].position_dim == 0) {
          c.diagnostics().add(players[j].first, players[j].second,
                              "keep-out needs a position: agent '" + name + "' is linear");
        }
      }
      if (index[0] >= 0 && index[0] == index[1]) c.error("players", "must be two different agents");
      k->player_a = index[0];
      k->player_b = index[1];
    }
    k->radius_m = c.number("radius_m", positive());
    k->continuous_time = c.boolean("continuous_time", true);
    c.finish();
    if (k->player_a < 0 || k->player_b < 0 || k->player_a == k->player_b) return k;
    const AgentInfo& a = agents[k->player_a];
    const AgentInfo& b = agents[k->player_b];
    k->name = "keep_out_" + a.name + "_" + b.name;
    k->position_dim = a.position_dim;
    if (a.position_dim != b.position_dim)
      c.error_here("keep-out players have positions of different dimension");
    if (context.continuous_time_depth_m && k->continuous_time) {
      const double accel = a.acceleration_max_m_s2 + b.acceleration_max_m_s2;
      if (a.acceleration_max_m_s2 > 0.0 && b.acceleration_max_m_s2 > 0.0)
        k->accumulator_eps = keep_out_accumulator_eps(*context.continuous_time_depth_m, accel);
      else
        c.error_here(
            "game.continuous_time_depth_m needs both keep-out players' acceleration bounds "
            "(thrust_max_N, accel_max_m_s2)");
    }
    return k;
  }
};

}  // namespace

void register_keep_out(PluginRegistry& registry) {
  registry.add(std::make_unique<const KeepOutPlugin>());
}

}  // namespace wolf
