#include "wolf/games/jamming/model.hpp"

#include <cmath>
#include <stdexcept>

namespace wolf {

JammingModel::JammingModel(const JointLayout& layout, ChiefOrbit chief, GroundStation station,
                           JammingParameters params)
    : chief_(std::move(chief)),
      station_(station),
      p_(params),
      xo_T_(layout.x_offset(params.target)),
      xo_J_(layout.x_offset(params.jammer)),
      uo_J_(layout.w_u_offset(params.jammer)) {
  if (layout.n(params.target) < 12 || layout.n(params.jammer) < 12)
    throw std::invalid_argument("jamming players must be spacecraft");
  if (!(params.detection_bound > 0.0 && params.detection_bound < 1.0))
    throw std::invalid_argument("detection probability bound must be in (0, 1)");
}

double JammingModel::intensity_bound() const {
  return -std::log(1.0 - p_.detection_bound);
}

std::vector<int> JammingModel::inputs() const {
  return positions_attitudes_thrust(xo_T_, xo_J_, uo_J_);
}

}  // namespace wolf
