#pragma once
// WOLF's planning game (the paper's Problem "Receding-Horizon, Dynamic-Tube
// PDGNEP"): the scenario's game with a dynamic tube on every player
// (tube_model.hpp: Phi and alpha states, v control, alpha and v boxes), every
// constraint tightened by the paper's theorem, the control bounds tightened
// by the ancillary controller's worst correction, and a small cost on v.
#include <memory>
#include <vector>

#include "wolf/runner/build_agents.hpp"
#include "wolf/runner/build_game.hpp"
#include "wolf/scenario/scenario.hpp"
#include "wolf/tube/robust_constraints.hpp"
#include "wolf/tube/tube_model.hpp"

namespace wolf {

struct TubeGame {
  std::vector<std::shared_ptr<const TubeModel>> models;  // per player
  std::vector<Eigen::VectorXd> phi_initial;              // Phi at the start of every plan
  std::vector<PlayerTube> views;                         // filled by make_robust
  // The truth's disturbance fraction f: the actuator delivers u + d with
  // |d_b| <= f |u_b|, so the authority rows keep (1 + f) |u*_b + du_b| within
  // the limit.
  double disturbance_fraction = 0.0;

  // [Phi_0; P = 0; Gamma = 0; alpha]: player i's tube state at the start of a plan (it
  // starts at the measured state, where the error is zero).
  Eigen::VectorXd initial_state(int player, double alpha) const;
};

// The augmentation build_game applies to the players; fills `tubes.models`.
// Throws InputError for agents WOLF cannot track (linear models, no control
// norm bound).
PlayerAugmentation tube_augmentation(const ScenarioSpec& scenario, const BuiltScenario& built,
                                     const ConfigSpec& config, TubeGame& tubes);

// Tightens every constraint of `game` (built with the augmentation), adds the
// authority rows and the tube-control costs. H_max: wolf.hessian_bounds.NAME
// of the config, else the bound the constraint's game gives
// (Constraint::curvature); a constraint
// with neither is an InputError. Rows 1-Lipschitz in a relative position also
// get the margin (a_a + a_b) dt^2 / 8 that covers the nominal between knots.
void make_robust(Game& game, const ConfigSpec& config, TubeGame& tubes);

}  // namespace wolf
