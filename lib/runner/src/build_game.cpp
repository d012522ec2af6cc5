#include "wolf/runner/build_game.hpp"

#include <cmath>
#include <limits>

#include "wolf/core/error.hpp"
#include "wolf/dynamics/spacecraft_model.hpp"
#include "wolf/game/quadratic_cost.hpp"

namespace wolf {
namespace {

// Trust-region scale of the spacecraft state: the step |x - xbar|_j <= r
// scale_j is measured in units of 10 m, 0.1 m/s, 0.1 (MRP) and 0.01 rad/s.
Eigen::VectorXd spacecraft_state_scale() {
  Eigen::VectorXd s(spacecraft::kStateDim);
  s.segment<3>(spacecraft::kPosition).setConstant(10.0);
  s.segment<3>(spacecraft::kVelocity).setConstant(0.1);
  s.segment<3>(spacecraft::kAttitude).setConstant(0.1);
  s.segment<3>(spacecraft::kBodyRate).setConstant(0.01);
  return s;
}

// A joint-state matrix or vector of the scenario's players, placed into the
// (possibly augmented) joint layout; augmented components are zero.
std::vector<int> joint_state_index(const JointLayout& scenario, const JointLayout& game) {
  std::vector<int> index;
  for (int i = 0; i < scenario.players(); ++i)
    for (int j = 0; j < scenario.n(i); ++j) index.push_back(game.x_offset(i) + j);
  return index;
}

Eigen::MatrixXd place(const Eigen::MatrixXd& M, const std::vector<int>& index, int n) {
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index r = 0; r < M.rows(); ++r)
    for (Eigen::Index c = 0; c < M.cols(); ++c) P(index[r], index[c]) = M(r, c);
  return P;
}

Eigen::VectorXd place(const Eigen::VectorXd& v, const std::vector<int>& index, int n) {
  Eigen::VectorXd P = Eigen::VectorXd::Zero(n);
  for (Eigen::Index r = 0; r < v.size(); ++r) P(index[r]) = v(r);
  return P;
}

Eigen::MatrixXd place_control(const Eigen::MatrixXd& R, int m) {
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(m, m);
  P.topLeftCorner(R.rows(), R.cols()) = R;
  return P;
}

}  // namespace

Game build_game(const ScenarioSpec& spec, const BuiltScenario& built,
                const PlayerAugmentation& augment) {
  std::vector<Diagnostic> errors;
  auto error = [&](const std::string& path, const std::string& message) {
    errors.push_back(spec.sources.at(path, message));
  };
  if (!spec.game) {
    error("game", "--mode falcon, falcon-rh and wolf need a 'game' section");
    throw InputError(errors);
  }
  Game game;
  game.dt_s = spec.game->dt_s;
  game.intervals = static_cast<int>(std::lround(spec.duration_s / spec.game->dt_s));
  game.continuous_time_eps = spec.game->continuous_time_depth_m
                                 ? std::numeric_limits<double>::infinity()
                                 : spec.game->continuous_time_eps;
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
      p.control_norm_bounds = {{spacecraft::kThrust, 3, a.thrust_max_N},
                               {spacecraft::kTorque, 3, a.torque_max_N_m}};
      p.state_norm_bounds = {{spacecraft::kAttitude, 3, spacecraft::kPlannedMrpBound}};
      p.state_scale = spacecraft_state_scale();
    } else if (a.model == ModelKind::kDoubleIntegrator && a.accel_max_m_s2 > 0.0) {
      p.control_norm_bounds = {{0, a.dim, a.accel_max_m_s2}};
    }
    game.players.push_back(std::move(p));
  }
  if (!errors.empty()) throw InputError(errors);

  if (augment) augment(game.players);
  const JointLayout layout(game.players);
  const std::vector<int> index = joint_state_index(built.layout, layout);
  for (std::size_t i = 0; i < spec.agents.size(); ++i) {
    const int m = layout.m(static_cast<int>(i));
    for (const auto& q : spec.agents[i].costs) {
      const Eigen::VectorXd x_ref = place(q.x_ref, index, layout.nx());
      game.players[i].costs.push_back(std::make_shared<QuadraticCost>(
          layout, static_cast<int>(i), place(q.Q, index, layout.nx()), place_control(q.R, m),
          place(q.Qf, index, layout.nx()), x_ref));
    }
  }
  game.finalize();
  return game;
}

}  // namespace wolf
