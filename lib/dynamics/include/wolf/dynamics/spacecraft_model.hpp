#pragma once
// A spacecraft near a Keplerian chief: nonlinear relative translation in the
// Hill frame stacked with MRP rigid-body attitude.
// State (12): [r_DC_H_m, v_DC_H_m_s, sigma_BN, omega_BN_B_rad_s]
// Control (6): [thrust_H_N, torque_B_N_m]
// Thrust is expressed in the Hill frame (a gimballed or multi-nozzle
// thruster set); translation and attitude couple through the games' costs
// and constraints (pointing, occlusion), not through the plant.
#include <memory>

#include "wolf/dynamics/chief_orbit.hpp"
#include "wolf/dynamics/stacked_model.hpp"

namespace wolf {

struct SpacecraftParameters {
  double mass_kg = 0.0;
  Eigen::Matrix3d inertia_kg_m2 = Eigen::Matrix3d::Zero();
};

VectorLayout spacecraft_state_layout();
VectorLayout spacecraft_control_layout();

// The blocks of those layouts by name, for code that indexes a spacecraft's
// state or control (tests check them against the layouts' offset_of).
namespace spacecraft {
inline constexpr int kPosition = 0;  // r_DC_H_m
inline constexpr int kVelocity = 3;  // v_DC_H_m_s
inline constexpr int kAttitude = 6;  // sigma_BN
inline constexpr int kBodyRate = 9;  // omega_BN_B_rad_s
inline constexpr int kStateDim = 12;
inline constexpr int kThrust = 0;  // thrust_H_N
inline constexpr int kTorque = 3;  // torque_B_N_m
inline constexpr int kControlDim = 6;
// |sigma_BN| <= kPlannedMrpBound while planning (rotations up to 253 deg from
// N): planning does not switch MRP sets, and a plan held at |sigma| <= 1
// cannot carry a spinning body through 180 deg (its steps turn infeasible)
// while the truth switches there; the singularity is at 360 deg.
inline constexpr double kPlannedMrpBound = 2.0;
}  // namespace spacecraft

std::unique_ptr<StackedModel> make_spacecraft_model(const ChiefOrbit& chief,
                                                    const SpacecraftParameters& params);

}  // namespace wolf
