#pragma once
// The two space games on top of the generic game machinery: their cost terms
// and constraints for planning, their coupled truth states (detection
// intensity, battery energy with the safe-mode event), and their metrics.
#include <memory>
#include <optional>
#include <string>

#include "wolf/game/game.hpp"
#include "wolf/game/jamming.hpp"
#include "wolf/game/sun_blocking.hpp"
#include "wolf/io/hdf5_file.hpp"
#include "wolf/io/scenario.hpp"
#include "wolf/runner/build_agents.hpp"
#include "wolf/sim/truth_simulator.hpp"

namespace wolf {

struct SpaceGameModels {
  std::shared_ptr<const JammingModel> jamming;
  std::shared_ptr<const SunBlockingModel> sun_blocking;
};

SpaceGameModels make_space_game_models(const ScenarioSpec& spec, const BuiltScenario& built,
                                       const JointLayout& layout);

// When the target's battery falls below its safe-mode threshold.
struct SafeMode {
  std::optional<double> t_s;
};

// Adds the games' stage costs (SINR, net power) and constraints (the
// jammer's detection budget) to a game whose players are already built.
void add_space_game_terms(const ScenarioSpec& spec, const SpaceGameModels& models, Game& game);

// Joint stage vector [x; u] from agents' states and plant inputs.
void joint_stage_vector(const JointLayout& layout, const std::vector<Eigen::VectorXd>& x,
                        const std::vector<Eigen::VectorXd>& u, Eigen::VectorXd& w);

// Joint stage vector of truth sample k, with the plant input u + d.
Eigen::VectorXd truth_stage(const JointLayout& layout, const TruthResult& truth, Eigen::Index k);

// The jammer's detection intensity Lambda, Lambda' = the model's rate.
class DetectionIntensity final : public CoupledState {
 public:
  DetectionIntensity(std::shared_ptr<const JammingModel> model, const JointLayout& layout);
  const VectorLayout& layout() const override { return vars_; }
  Eigen::VectorXd initial_value() const override { return Eigen::VectorXd::Zero(1); }
  void rate(double t, const std::vector<Eigen::VectorXd>& x, const std::vector<Eigen::VectorXd>& u,
            const VecRef& y, VecOut ydot) const override;

 private:
  std::shared_ptr<const JammingModel> model_;
  JointLayout layout_;
  VectorLayout vars_;
  mutable Eigen::VectorXd w_;
};

// The target's battery energy E: E' = P_net, clamped smoothly at capacity
// and at empty,
//   E' = h(P_net) (1 - sig((E - E_cap) / delta)) - h(-P_net) (1 - exp(-E / delta))_+
// with h the smooth positive part: near empty the unmet load decays E
// exponentially, so E never turns negative. Its event (the state of charge
// falling below the safe-mode threshold) starts the safe mode.
class BatteryEnergy final : public CoupledState {
 public:
  BatteryEnergy(std::shared_ptr<const SunBlockingModel> model, const JointLayout& layout,
                BatterySpec battery, std::shared_ptr<SafeMode> safe_mode);
  const VectorLayout& layout() const override { return vars_; }
  Eigen::VectorXd initial_value() const override;
  void rate(double t, const std::vector<Eigen::VectorXd>& x, const std::vector<Eigen::VectorXd>& u,
            const VecRef& y, VecOut ydot) const override;
  int event_count() const override { return 1; }
  void event_functions(const VecRef& y, VecOut g) const override;
  void on_event(int index, double t) const override;

 private:
  std::shared_ptr<const SunBlockingModel> model_;
  JointLayout layout_;
  BatterySpec battery_;
  std::shared_ptr<SafeMode> safe_mode_;
  VectorLayout vars_;
  mutable Eigen::VectorXd w_;
};

// Coupled states flown with the truth simulation.
class GameTruthStates {
 public:
  GameTruthStates(const ScenarioSpec& spec, const SpaceGameModels& models,
                  const JointLayout& layout);
  std::vector<const CoupledState*> states() const;
  const std::shared_ptr<SafeMode>& safe_mode() const { return safe_mode_; }
  // The agent disabled by the safe mode, if the game has one.
  std::optional<int> safe_mode_agent() const { return safe_mode_agent_; }
  // How much of the integral constraint `constraint_name` the truth has spent
  // so far, read from the coupled states' current values (one vector per
  // state, in the order of states()); none if no truth state integrates it.
  std::optional<double> spent(const std::string& constraint_name,
                              const std::vector<Eigen::VectorXd>& coupled_values) const;
  // The same over a whole truth run: the integral at every truth sample, as
  // CVODE integrated it; none if no truth state integrates it.
  std::optional<Eigen::VectorXd> spent_history(const std::string& constraint_name,
                                               const TruthResult& truth) const;

 private:
  std::vector<std::unique_ptr<CoupledState>> states_;
  std::optional<std::size_t> detection_state_;
  std::shared_ptr<SafeMode> safe_mode_ = std::make_shared<SafeMode>();
  std::optional<int> safe_mode_agent_;
};

// A control law that outputs zero once the safe mode is active.
class SafeModeGate final : public ControlLaw {
 public:
  SafeModeGate(const ControlLaw& inner, std::shared_ptr<const SafeMode> safe_mode)
      : inner_(inner), safe_mode_(std::move(safe_mode)) {}
  int control_dim() const override { return inner_.control_dim(); }
  void control(double t, const VecRef& x, VecOut u) const override;
  std::vector<double> breakpoints() const override { return inner_.breakpoints(); }

 private:
  const ControlLaw& inner_;
  std::shared_ptr<const SafeMode> safe_mode_;
};

// Writes /metrics/jamming or /metrics/sun_blocking and returns summary lines.
std::string write_game_metrics(Hdf5Writer& h5, const ScenarioSpec& spec,
                               const SpaceGameModels& models, const JointLayout& layout,
                               const TruthResult& truth, const GameTruthStates& states);

}  // namespace wolf
