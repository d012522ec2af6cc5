#include "wolf/sim/integrator_config.hpp"

namespace wolf {

IntegratorSettings read_integrator_config(MapReader r) {
  IntegratorSettings s;
  const std::string method = r.choice("method", {"adams", "bdf"}, "adams");
  s.method =
      method == "bdf" ? IntegratorSettings::Method::kBdf : IntegratorSettings::Method::kAdams;
  s.rtol = r.number("rtol", 1e-9, in_range(1e-14, 1e-2));
  s.atol = r.number("atol", 1e-9, positive());
  s.max_steps = r.integer("max_steps", 100000, 1, 1000000000);
  s.saturate_inputs = r.boolean("saturate_inputs", false);
  r.finish();
  return s;
}

}  // namespace wolf
