#pragma once
// The config section `wolf`: the dynamic tubes (the paper's user parameters)
// and the tightening's Hessian bounds. Keys and their meaning:
// configs/default.yaml.
#include <map>
#include <optional>
#include <string>

#include "wolf/io/yaml_reader.hpp"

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

WolfConfig read_wolf_config(MapReader r);

}  // namespace wolf
