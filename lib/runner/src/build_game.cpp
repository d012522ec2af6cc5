#include "wolf/runner/build_game.hpp"

#include <cmath>

#include "wolf/core/error.hpp"
#include "wolf/game/keep_out.hpp"
#include "wolf/game/quadratic_cost.hpp"

namespace wolf {
namespace {

// Trust-region scale of the spacecraft state: the step |x - xbar|_j <= r
// scale_j is measured in units of 10 m, 0.1 m/s, 0.1 (MRP) and 0.01 rad/s.
Eigen::VectorXd spacecraft_state_scale() {
  Eigen::VectorXd s(12);
  s << 10, 10, 10, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.01, 0.01, 0.01;
  return s;
}

int position_dim(const AgentSpec& a) {
  return a.model == ModelKind::kSpacecraft ? 3 : a.dim;
}

}  // namespace

Game build_game(const ScenarioSpec& spec, const BuiltScenario& built) {
  std::vector<Diagnostic> errors;
  auto error = [&](const std::string& path, const std::string& message) {
    errors.push_back({spec.file, 0, 0, path, message});
  };
  if (!spec.game) {
    error("game", "--mode falcon needs a 'game' section");
    throw InputError(errors);
  }
  Game game;
  game.dt_s = spec.game->dt_s;
  game.intervals = static_cast<int>(std::lround(spec.duration_s / spec.game->dt_s));
  game.continuous_time_eps = spec.game->continuous_time_eps;
  game.continuous_time_substeps = spec.game->continuous_time_substeps;
  for (std::size_t i = 0; i < spec.agents.size(); ++i) {
    const AgentSpec& a = spec.agents[i];
    const std::string path = "agents[" + std::to_string(i) + "]";
    if (a.costs.empty()) error(path + ".cost", "every player of a game needs a cost");
    if (!a.schedule.empty())
      error(path + ".schedule", "scripted schedules are for --mode propagate");
    Player p;
    p.name = a.name;
    p.model = std::shared_ptr<const DynamicsModel>(built.agents[i].model.get(), [](auto*) {});
    p.x0 = a.x0;
    if (a.model == ModelKind::kSpacecraft) {
      p.control_norm_bounds = {{0, 3, a.thrust_max_N}, {3, 3, a.torque_max_N_m}};
      p.state_norm_bounds = {{6, 3, 1.0}};  // |sigma_BN| <= 1 while planning
      p.state_scale = spacecraft_state_scale();
    } else if (a.model == ModelKind::kDoubleIntegrator && a.accel_max_m_s2 > 0.0) {
      p.control_norm_bounds = {{0, a.dim, a.accel_max_m_s2}};
    }
    game.players.push_back(std::move(p));
  }
  for (std::size_t c = 0; c < spec.game->keep_out.size(); ++c) {
    const KeepOutSpec& k = spec.game->keep_out[c];
    if (position_dim(spec.agents[k.player_a]) != position_dim(spec.agents[k.player_b]))
      error("game.constraints[" + std::to_string(c) + "]",
            "keep-out players have positions of different dimension");
  }
  if (!errors.empty()) throw InputError(errors);

  const JointLayout layout(game.players);
  for (std::size_t i = 0; i < spec.agents.size(); ++i)
    for (const auto& q : spec.agents[i].costs)
      game.players[i].costs.push_back(
          std::make_shared<QuadraticCost>(layout, static_cast<int>(i), q.Q, q.R, q.Qf, q.x_ref));
  for (std::size_t c = 0; c < spec.game->keep_out.size(); ++c) {
    const KeepOutSpec& k = spec.game->keep_out[c];
    Constraint con;
    con.name = "keep_out_" + spec.agents[k.player_a].name + "_" + spec.agents[k.player_b].name;
    con.function = std::make_shared<KeepOutConstraint>(
        layout, k.player_a, 0, k.player_b, 0, position_dim(spec.agents[k.player_a]), k.radius_m);
    con.continuous_time = k.continuous_time;
    game.constraints.push_back(std::move(con));
  }
  game.finalize();
  return game;
}

}  // namespace wolf
