#pragma once
// Model error between the planning models and the truth plant: each agent's
// truth mass and inertia are off by uniform scale factors,
//   m_truth = (1 + e_m) m,   J_truth = (1 + e_J) J.
// For the translational and rotational dynamics this is exactly an error in
// the control's effectiveness (the gyroscopic term's scale cancels):
//   v'     = ... + F / ((1 + e_m) m),
//   omega' = J^-1 (tau / (1 + e_J) - omega x J omega),
// so the truth plant receives s_b (u_b + d_b) on each control block b, with
// s_b = 1 / (1 + e_J) on torque blocks and 1 / (1 + e_m) on every other
// block (forces, and the accelerations of point-mass models). The errors are
// drawn per agent from (seed, agent index), uniformly in [-fraction,
// fraction] ("random"), or set to -fraction ("worst_case": the lightest
// truth, whose over-response |s - 1| = f / (1 - f) is the largest).
#include <Eigen/Core>
#include <cstdint>

#include "wolf/dynamics/layout.hpp"

namespace wolf {

struct ModelErrorSettings {
  enum class Process { kRandom, kWorstCase };
  double mass_fraction = 0.0;     // |e_m| <= mass_fraction < 1
  double inertia_fraction = 0.0;  // |e_J| <= inertia_fraction < 1
  Process process = Process::kRandom;
};

struct ModelErrorDraw {
  double mass_error = 0.0;     // e_m
  double inertia_error = 0.0;  // e_J
};

ModelErrorDraw draw_model_error(const ModelErrorSettings& settings, std::uint64_t seed,
                                int agent_index);

// s per control component (the factor of its block).
Eigen::VectorXd control_effectiveness(const VectorLayout& controls, const ModelErrorDraw& error);

// The largest |s - 1| the settings allow: the relative error of the applied
// control that the tubes must cover on top of the disturbance.
double effectiveness_error_bound(const ModelErrorSettings& settings);

}  // namespace wolf
