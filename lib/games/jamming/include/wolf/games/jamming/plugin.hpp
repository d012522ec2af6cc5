#pragma once
// The jamming game as a plug-in (game_plugin.hpp): section `game.jamming`,
// the SINR costs and the jammer's detection budget, the detection intensity
// flown with the truth, metrics under /metrics/jamming.
#include <memory>

#include "wolf/games/game_plugin.hpp"
#include "wolf/games/jamming/model.hpp"
#include "wolf/games/registry.hpp"

namespace wolf {

struct JammingSection final : GameSection {
  JammingParameters params;  // player indices resolved from the names
  GroundStation station;
  double sinr_weight = 1.0;  // cost per unit SINR per second
  // Shared by every build: the detection budget and the truth's intensity.
  std::shared_ptr<const TruthIntegral> detection =
      std::make_shared<TruthIntegral>(TruthIntegral{"detection intensity"});

  std::unique_ptr<GameInstance> build(const GameContext& context) const override;
};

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

void register_jamming(PluginRegistry& registry);

}  // namespace wolf
