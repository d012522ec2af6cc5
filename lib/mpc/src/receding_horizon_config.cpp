#include "wolf/mpc/receding_horizon_config.hpp"

#include <string>

#include "wolf/core/error.hpp"

namespace wolf {

RecedingHorizonConfig read_receding_horizon_config(MapReader r) {
  RecedingHorizonConfig rh;
  rh.horizon_s = r.number("horizon_s", rh.horizon_s, positive());
  rh.replan_interval_s = r.number("replan_interval_s", rh.replan_interval_s, positive());
  if (rh.replan_interval_s > rh.horizon_s)
    r.error("replan_interval_s", "must not exceed horizon_s");
  rh.step_certificate = r.choice("nash_certificate", {"off", "every_step"}, "off") == "every_step";
  if (r.has("w_init")) rh.w_init = r.number("w_init", 0.0, positive());
  rh.iteration_log = r.boolean("iteration_log", rh.iteration_log);
  rh.warm_multipliers = r.boolean("warm_multipliers", rh.warm_multipliers);
  rh.carried_weight_fraction =
      r.number("carried_weight_fraction", rh.carried_weight_fraction, in_range(0.0, 1.0));
  rh.warm_start_subproblem = r.boolean("warm_start_subproblem", rh.warm_start_subproblem);
  rh.borrow_factor = r.number("borrow_factor", rh.borrow_factor, [](double v) {
    return v >= 1.0 ? std::string()
                    : "must be at least 1 (1: never borrow), got " + format_number(v);
  });
  r.finish();
  return rh;
}

}  // namespace wolf
