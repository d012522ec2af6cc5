#pragma once
// The sun-blocking game as a plug-in (game_plugin.hpp): section
// `game.sun_blocking`, the net-power costs, the target's battery flown with
// the truth (its safe mode switches the target off), metrics under
// /metrics/sun_blocking.
#include <memory>
#include <optional>

#include "wolf/games/game_plugin.hpp"
#include "wolf/games/registry.hpp"
#include "wolf/games/sun_blocking/model.hpp"

namespace wolf {

struct BatterySpec {
  double capacity_J = 0.0;
  double initial_soc = 1.0;
  double safe_mode_soc = 0.2;
  double clamp_width_J = 100.0;  // smoothing of the full-battery clamp
};

struct SunBlockingSection final : GameSection {
  SunBlockingParameters params;  // player indices resolved from the names
  double power_weight = 1.0;     // cost per watt per second
  BatterySpec battery;

  std::unique_ptr<GameInstance> build(const GameContext& context) const override;
};

// The target's battery energy E: E' = P_net, clamped smoothly at capacity
// and at empty,
//   E' = h(P_net) (1 - exp(-(E_cap - E) / delta))_+ - h(-P_net) (1 - exp(-E / delta))_+
// with h the smooth positive part: near empty the unmet load decays E
// exponentially, so E never turns negative. Its event (the state of charge
// falling below the safe-mode threshold) sets *safe_mode_t_s.
class BatteryEnergy final : public CoupledState {
 public:
  BatteryEnergy(std::shared_ptr<const SunBlockingModel> model, const JointLayout& layout,
                BatterySpec battery, std::shared_ptr<std::optional<double>> safe_mode_t_s);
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
  std::shared_ptr<std::optional<double>> safe_mode_t_s_;
  VectorLayout vars_;
  mutable Eigen::VectorXd w_;
};

void register_sun_blocking(PluginRegistry& registry);

}  // namespace wolf
