#pragma once
// The config section `receding_horizon`: look-ahead, replanning interval and
// the steps' logs. Keys and their meaning: configs/default.yaml.
#include <optional>

#include "wolf/io/yaml_reader.hpp"

namespace wolf {

struct RecedingHorizonConfig {
  double horizon_s = 30.0;          // look-ahead of each solve (capped at the end)
  double replan_interval_s = 10.0;  // the plan is flown this long before the next solve
  bool step_certificate = false;    // a Nash certificate of every step's plan
  bool iteration_log = false;       // every step's SCP iterations in /solver/step_iterations
  // Initial augmented-Lagrangian weight of the steps (warm-started near
  // feasibility); none: falcon.w_init.
  std::optional<double> w_init;
  // RecedingHorizonSettings' warm multipliers, carried subproblem point and
  // budget borrowing.
  bool warm_multipliers = true;
  double carried_weight_fraction = 0.01;
  bool warm_start_subproblem = false;
  double borrow_factor = 2.0;
};

RecedingHorizonConfig read_receding_horizon_config(MapReader r);

}  // namespace wolf
