#include "wolf/runner/build_agents.hpp"

#include "wolf/dynamics/linear_model.hpp"
#include "wolf/dynamics/spacecraft_model.hpp"

namespace wolf {

const char* to_string(ModelKind kind) {
  switch (kind) {
    case ModelKind::kSpacecraft:
      return "spacecraft";
    case ModelKind::kDoubleIntegrator:
      return "double_integrator";
    case ModelKind::kLinear:
      return "linear";
  }
  return "unknown";
}

BuiltScenario build_scenario(const ScenarioSpec& spec) {
  BuiltScenario built;
  if (spec.chief) built.chief.emplace(*spec.chief);
  for (const AgentSpec& a : spec.agents) {
    BuiltAgent agent;
    agent.name = a.name;
    agent.kind = a.model;
    switch (a.model) {
      case ModelKind::kSpacecraft:
        agent.model = make_spacecraft_model(*built.chief, a.spacecraft);
        agent.actuator_limits = {{"thrust", spacecraft::kThrust, 3, a.thrust_max_N},
                                 {"torque", spacecraft::kTorque, 3, a.torque_max_N_m}};
        break;
      case ModelKind::kDoubleIntegrator:
        agent.model = std::make_unique<LinearModel>(make_double_integrator(a.dim));
        if (a.accel_max_m_s2 > 0.0) agent.actuator_limits = {{"accel", 0, a.dim, a.accel_max_m_s2}};
        break;
      case ModelKind::kLinear:
        agent.model = std::make_unique<LinearModel>(a.A, a.B);
        break;
    }
    std::vector<PiecewiseConstantControl::Segment> segments;
    for (const auto& s : a.schedule) segments.push_back({s.t_start_s, s.t_end_s, s.u});
    agent.schedule =
        std::make_unique<PiecewiseConstantControl>(agent.model->control_dim(), std::move(segments));
    agent.x0 = a.x0;
    built.agents.push_back(std::move(agent));
  }
  std::vector<Player> players;
  for (const BuiltAgent& a : built.agents) {
    Player p;
    p.model = std::shared_ptr<const DynamicsModel>(a.model.get(), [](auto*) {});
    players.push_back(std::move(p));
  }
  built.layout = JointLayout(players);
  return built;
}

}  // namespace wolf
