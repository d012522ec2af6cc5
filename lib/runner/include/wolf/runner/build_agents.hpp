#pragma once
// Turns a validated scenario into models, control laws and initial states.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "wolf/dynamics/chief_orbit.hpp"
#include "wolf/dynamics/model.hpp"
#include "wolf/scenario/scenario.hpp"
#include "wolf/sim/control_law.hpp"
#include "wolf/sim/truth_simulator.hpp"

namespace wolf {

struct BuiltAgent {
  std::string name;
  ModelKind kind = ModelKind::kSpacecraft;
  std::unique_ptr<DynamicsModel> model;
  std::unique_ptr<ControlLaw> schedule;  // the scripted open-loop controls
  Eigen::VectorXd x0;
  // Actuator limits (spacecraft: thrust, torque; a double integrator's
  // acceleration bound): audited on the truth, optionally saturated.
  std::vector<InputLimit> actuator_limits;
};

struct BuiltScenario {
  std::optional<ChiefOrbit> chief;
  std::vector<BuiltAgent> agents;
  // The agents' joint layout: what the truth flies, and a game's players
  // before any planning states are appended.
  JointLayout layout;
};

BuiltScenario build_scenario(const ScenarioSpec& spec);
const char* to_string(ModelKind kind);

}  // namespace wolf
