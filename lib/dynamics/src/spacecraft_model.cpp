#include "wolf/dynamics/spacecraft_model.hpp"

#include "wolf/dynamics/attitude_model.hpp"
#include "wolf/dynamics/relative_orbit_model.hpp"

namespace wolf {

VectorLayout spacecraft_state_layout() {
  return RelativeOrbitModel::state_layout_spec().concatenated(AttitudeModel::state_layout_spec());
}

VectorLayout spacecraft_control_layout() {
  return RelativeOrbitModel::control_layout_spec().concatenated(
      AttitudeModel::control_layout_spec());
}

std::unique_ptr<StackedModel> make_spacecraft_model(const ChiefOrbit& chief,
                                                    const SpacecraftParameters& params) {
  std::vector<std::unique_ptr<DynamicsModel>> parts;
  parts.push_back(std::make_unique<RelativeOrbitModel>(chief, params.mass_kg));
  parts.push_back(std::make_unique<AttitudeModel>(params.inertia_kg_m2));
  return std::make_unique<StackedModel>(std::move(parts));
}

}  // namespace wolf
