#include "wolf/games/jamming/model.hpp"

#include <cmath>
#include <stdexcept>

namespace wolf {

JammingModel::JammingModel(const JointLayout& layout, ChiefOrbit chief, GroundStation station,
                           JammingParameters params)
    : chief_(std::move(chief)),
      station_(station),
      p_(params),
      T_(layout, params.target),
      J_(layout, params.jammer) {
  if (!(params.detection_bound > 0.0 && params.detection_bound < 1.0))
    throw std::invalid_argument("detection probability bound must be in (0, 1)");
}

double JammingModel::intensity_bound() const {
  return -std::log(1.0 - p_.detection_bound);
}

Constraint::SmoothNormTerm JammingModel::thruster_rate_term() const {
  return {0, J_.thrust, 3, 1.0 / p_.jammer_mass_kg, p_.eps_accel_m_s2, p_.thruster_rate_per_m_s2_s};
}

std::vector<int> JammingModel::inputs() const {
  return positions_attitudes_thrust(T_, J_, J_);
}

}  // namespace wolf
