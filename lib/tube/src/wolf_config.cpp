#include "wolf/tube/wolf_config.hpp"

#include <algorithm>

namespace wolf {

WolfConfig read_wolf_config(MapReader r) {
  WolfConfig w;
  w.lambda_translation_1_s =
      r.number("lambda_translation_1_s", w.lambda_translation_1_s, positive());
  w.lambda_rotation_1_s = r.number("lambda_rotation_1_s", w.lambda_rotation_1_s, positive());
  w.alpha_min_1_s = r.number("alpha_min_1_s", w.alpha_min_1_s, positive());
  w.alpha_max_1_s = r.number("alpha_max_1_s", w.alpha_max_1_s, positive());
  w.alpha_initial_1_s = r.number("alpha_initial_1_s", w.alpha_initial_1_s, positive());
  if (!(w.alpha_min_1_s <= w.alpha_initial_1_s && w.alpha_initial_1_s <= w.alpha_max_1_s))
    r.error("alpha_initial_1_s", "need alpha_min_1_s <= alpha_initial_1_s <= alpha_max_1_s");
  // The layer may not shrink faster than the errors decay on the sliding
  // manifold (rate lambda): the paper's parameter range (its gamma = Phi /
  // alpha needs it; WOLF's error bounds P and Gamma do not).
  if (w.alpha_max_1_s > std::min(w.lambda_translation_1_s, w.lambda_rotation_1_s))
    r.error("alpha_max_1_s",
            "must not exceed the sliding slopes lambda_*_1_s (the layer may not shrink faster "
            "than the errors decay)");
  w.v_max_1_s2 = r.number("v_max_1_s2", w.v_max_1_s2, positive());
  w.phi_initial_translation_m_s =
      r.number("phi_initial_translation_m_s", w.phi_initial_translation_m_s, positive());
  w.phi_initial_rotation_rad_s =
      r.number("phi_initial_rotation_rad_s", w.phi_initial_rotation_rad_s, positive());
  w.eta_translation_m_s2 = r.number("eta_translation_m_s2", w.eta_translation_m_s2, positive());
  w.eta_rotation_rad_s2 = r.number("eta_rotation_rad_s2", w.eta_rotation_rad_s2, positive());
  if (w.phi_initial_translation_m_s < w.eta_translation_m_s2 / w.alpha_max_1_s)
    r.error("phi_initial_translation_m_s",
            "must be at least eta_translation_m_s2 / alpha_max_1_s (the layer's floor)");
  if (w.phi_initial_rotation_rad_s < w.eta_rotation_rad_s2 / w.alpha_max_1_s)
    r.error("phi_initial_rotation_rad_s",
            "must be at least eta_rotation_rad_s2 / alpha_max_1_s (the layer's floor)");
  w.v_weight = r.number("v_weight", w.v_weight, positive());
  w.coupling_margin = r.number("coupling_margin", w.coupling_margin, in_range(1.0, 100.0));
  w.rate_bound_rad_s = r.number("rate_bound_rad_s", w.rate_bound_rad_s, positive());
  if (r.has("planned_disturbance_fraction"))
    w.planned_disturbance_fraction =
        r.number("planned_disturbance_fraction", 0.0, in_half_open(0.0, 1.0));
  if (r.has("hessian_bounds")) {
    MapReader h = r.map("hessian_bounds");
    for (const std::string& name : h.keys()) {
      HessianBoundSpec& b = w.hessian_bounds[name];
      b.path = h.child_path(name);
      if (!h.is_mapping(name)) {
        b.other = h.number(name, non_negative());
        continue;
      }
      MapReader blocks = h.map(name);
      for (const std::string& key : blocks.keys()) {
        if (key == "gradient_smoothing") {
          b.gradient_smoothing = blocks.number(key, in_range(0.0, 1.0));
          continue;
        }
        const double value = blocks.number(key, non_negative());
        if (key == "other") {
          b.other = value;
        } else if (key.find('.') == std::string::npos) {
          blocks.error(key,
                       "expected PLAYER.BLOCK (an agent and a block of its state or control, "
                       "e.g. inspector.sigma_BN) or other");
        } else {
          b.blocks[key] = value;
        }
      }
      if (!blocks.has("other"))
        blocks.error_here("needs 'other': the bound on every block not listed");
      blocks.finish();
    }
    h.finish();
  } else {
    r.allow("hessian_bounds");
  }
  r.finish();
  return w;
}

}  // namespace wolf
