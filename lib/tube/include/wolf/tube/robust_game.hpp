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

namespace wolf {

// A bound for the tightening (robust_constraints.hpp): either one H_max for
// every component (the paper) or a diagonal bound per block of the joint
// stage vector ("player.block", e.g. "inspector.sigma_BN") with `other` for the
// rest.
struct HessianBoundSpec {
  std::map<std::string, double> blocks;
  double other = 0.0;
  double gradient_smoothing = 0.0;  // kappa of TightenedConstraint
  std::string path;                 // its location in the config, for errors
};

// --mode wolf: the dynamic tubes (the paper's user parameters) and the
// tightening. See configs/default.yaml for each key's meaning.
struct WolfConfig {
  double lambda_translation_1_s = 0.1;  // sliding slopes
  double lambda_rotation_1_s = 0.1;
  double alpha_min_1_s = 0.01, alpha_max_1_s = 0.1, alpha_initial_1_s = 0.1;
  double v_max_1_s2 = 1e-3;
  double phi_initial_translation_m_s = 1e-4, phi_initial_rotation_rad_s = 1e-4;
  double eta_translation_m_s2 = 1e-6, eta_rotation_rad_s2 = 1e-6;
  double v_weight = 1.0;  // cost per (1/s^2)^2 per second on the tube control v
  double coupling_margin = 1.5;
  double rate_bound_rad_s = 0.2;  // body rates the correction bound covers
  // The disturbance fraction the tubes are sized for; none: the scenario's
  // (a robustness study flies another one than it plans for).
  std::optional<double> planned_disturbance_fraction;
  std::map<std::string, HessianBoundSpec> hessian_bounds;  // per constraint name
};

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
