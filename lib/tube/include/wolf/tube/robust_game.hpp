#pragma once
// WOLF's planning game (the paper's Problem "Receding-Horizon, Dynamic-Tube
// PDGNEP"): a game with a dynamic tube on every player (tube_model.hpp: Phi
// and alpha states, v control, alpha and v boxes), every constraint tightened
// by the paper's theorem (robust_constraints.hpp), the control bounds
// tightened by the ancillary controller's worst correction, and a small cost
// on v. The settings are the config's `wolf` section (WolfConfig).
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "wolf/core/error.hpp"
#include "wolf/dynamics/model.hpp"
#include "wolf/game/game.hpp"
#include "wolf/tube/robust_constraints.hpp"
#include "wolf/tube/tube_model.hpp"
#include "wolf/tube/wolf_config.hpp"

namespace wolf {

// An agent a tube tracks.
struct TrackedAgent {
  enum class Kind { kSpacecraft, kDoubleIntegrator } kind = Kind::kSpacecraft;
  int dim = 3;                           // a double integrator's axes
  const DynamicsModel* plant = nullptr;  // the agent's own model (no tube states)
};

// What the tubes are built for.
struct TubeInputs {
  std::vector<TrackedAgent> agents;  // in player order
  // The truth's disturbance fraction f_d (|d_b| <= f_d |u_b|) and the whole
  // control uncertainty f_d + f_e (1 + f_d) with the model's control
  // effectiveness error f_e, below 1.
  double disturbance_fraction = 0.0;
  double uncertainty_fraction = 0.0;
};

struct TubeGame {
  std::vector<std::shared_ptr<const TubeModel>> models;  // per player
  std::vector<Eigen::VectorXd> phi_initial;              // Phi at the start of every plan
  std::vector<PlayerTube> views;                         // filled by make_robust
  // The truth's disturbance fraction f: the actuator delivers u + d with
  // |d_b| <= f |u_b|, so the authority rows keep (1 + f) |u*_b + du_b| within
  // the limit.
  double disturbance_fraction = 0.0;

  // [Phi_0; P = 0; Gamma = 0; alpha]: player i's tube state at the start of a
  // plan (it starts at the measured state, where the error is zero).
  Eigen::VectorXd initial_state(int player, double alpha) const;
};

// The augmentation a game's build applies to its players; fills
// `tubes.models` when applied. `inputs` and `wolf` must outlive it.
PlayerAugmentation tube_augmentation(const TubeInputs& inputs, const WolfConfig& wolf,
                                     TubeGame& tubes);

// Tightens every constraint of `game` (built with the augmentation), adds the
// authority rows and the tube-control costs. H_max: wolf.hessian_bounds.NAME
// of the config, else the bound the constraint's game gives
// (Constraint::curvature); a constraint with neither is an InputError
// located by `config_sources`. Rows 1-Lipschitz in a relative position also
// get the margin (a_a + a_b) dt^2 / 8 that covers the nominal between knots.
void make_robust(Game& game, const WolfConfig& wolf, const SourceMap& config_sources,
                 TubeGame& tubes);

}  // namespace wolf
