#pragma once
// The coupled truth states of a run's games (game_plugin.hpp), flown with the
// truth simulation: where each one's columns are, which one integrates each
// integral constraint, and which agents a truth event has switched off.
#include <memory>
#include <optional>
#include <vector>

#include "wolf/games/game_plugin.hpp"
#include "wolf/sim/control_law.hpp"

namespace wolf {

class GameTruthStates {
 public:
  explicit GameTruthStates(const std::vector<std::shared_ptr<const GameInstance>>& games);

  // In the order of their columns in TruthResult::coupled.
  std::vector<const CoupledState*> states() const;
  // The columns of `state` (one of states()) over a whole truth run.
  Eigen::MatrixXd history(const CoupledState& state, const TruthResult& truth) const;

  // How much of the integral constraint `c` the truth has spent so far, read
  // from the coupled states' current values (one vector per state, in the
  // order of states()); none if no truth state integrates it.
  std::optional<double> spent(const Constraint& c,
                              const std::vector<Eigen::VectorXd>& coupled_values) const;
  // The same over a whole truth run: the integral at every truth sample, as
  // CVODE integrated it; none if no truth state integrates it.
  std::optional<Eigen::VectorXd> spent_history(const Constraint& c, const TruthResult& truth) const;

  // The agents a truth event may switch off.
  const std::vector<AgentShutdown>& shutdowns() const { return shutdowns_; }
  // When `agent` was switched off, if it has been so far.
  std::optional<double> shutdown_time(int agent) const;

 private:
  // The index in states() of the state integrating `c`'s rate.
  std::optional<std::size_t> integrating(const Constraint& c) const;
  Eigen::Index first_column(std::size_t index) const;

  std::vector<GameTruthState> states_;
  std::vector<AgentShutdown> shutdowns_;
};

// A control law that outputs zero once its agent has been switched off.
class ShutdownGate final : public ControlLaw {
 public:
  ShutdownGate(const ControlLaw& inner, AgentShutdown shutdown)
      : inner_(inner), shutdown_(std::move(shutdown)) {}
  int control_dim() const override { return inner_.control_dim(); }
  void control(double t, const VecRef& x, VecOut u) const override;
  std::vector<double> breakpoints() const override { return inner_.breakpoints(); }

 private:
  const ControlLaw& inner_;
  AgentShutdown shutdown_;
};

// Joint stage vector [x; u] of `layout` from the agents' states and plant
// inputs (each agent's first layout.n(i) states).
void joint_stage_vector(const JointLayout& layout, const std::vector<Eigen::VectorXd>& x,
                        const std::vector<Eigen::VectorXd>& u, Eigen::VectorXd& w);

// Joint stage vector of truth sample k, with the plant input u + d.
Eigen::VectorXd truth_stage(const JointLayout& layout, const TruthResult& truth, Eigen::Index k);

}  // namespace wolf
