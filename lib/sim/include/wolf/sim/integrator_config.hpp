#pragma once
// The config section `integrator`: the truth integrator's settings
// (IntegratorSettings, truth_simulator.hpp). Keys and their meaning:
// configs/default.yaml.
#include "wolf/io/yaml_reader.hpp"
#include "wolf/sim/truth_simulator.hpp"

namespace wolf {

IntegratorSettings read_integrator_config(MapReader r);

}  // namespace wolf
