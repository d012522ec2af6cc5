#include "wolf/falcon/falcon_config.hpp"

namespace wolf {

FalconConfig read_falcon_config(MapReader r) {
  FalconConfig c;
  ScvxSettings& s = c.scvx;
  s.max_iterations = static_cast<int>(r.integer("max_iterations", s.max_iterations, 1, 100000));
  s.eps_opt = r.number("eps_opt", s.eps_opt, positive());
  s.eps_feas = r.number("eps_feas", s.eps_feas, positive());
  s.rho0 = r.number("rho0", s.rho0, in_range(0.0, 1.0));
  s.rho1 = r.number("rho1", s.rho1, in_range(0.0, 1.0));
  s.rho2 = r.number("rho2", s.rho2, in_range(0.0, 1.0));
  if (!(s.rho0 <= s.rho1 && s.rho1 <= s.rho2)) r.error("rho1", "need rho0 <= rho1 <= rho2");
  s.alpha1 = r.number("alpha1", s.alpha1, in_range(1.0 + 1e-12, 1e6));
  s.alpha2 = r.number("alpha2", s.alpha2, in_range(1.0 + 1e-12, 1e6));
  s.beta = r.number("beta", s.beta, in_range(1.0, 1e6));
  s.gamma = r.number("gamma", s.gamma, in_half_open(0.0, 1.0));
  s.w_init = r.number("w_init", s.w_init, positive());
  s.w_max = r.number("w_max", s.w_max, positive());
  s.feasibility_progress =
      r.number("feasibility_progress", s.feasibility_progress, in_range(0.0, 1.0));
  s.multiplier_update =
      r.choice("multiplier_update", {"residual", "subproblem"}, "residual") == "residual"
          ? MultiplierUpdate::kResidual
          : MultiplierUpdate::kSubproblem;
  s.r_init = r.number("r_init", s.r_init, positive());
  s.r_min = r.number("r_min", s.r_min, positive());
  s.r_max = r.number("r_max", s.r_max, positive());
  if (!(s.r_min <= s.r_init && s.r_init <= s.r_max))
    r.error("r_init", "need r_min <= r_init <= r_max");
  c.proximal_weight = r.number("proximal_weight", 0.0, non_negative());
  c.ipopt_tol = r.number("ipopt_tol", c.ipopt_tol, positive());
  c.ipopt_max_iter = static_cast<int>(r.integer("ipopt_max_iter", c.ipopt_max_iter, 1, 1000000));
  c.ipopt_mehrotra = r.boolean("ipopt_mehrotra", c.ipopt_mehrotra);
  c.ipopt_mu_init = r.number("ipopt_mu_init", c.ipopt_mu_init, positive());
  c.ipopt_warm_start_mu_init =
      r.number("ipopt_warm_start_mu_init", c.ipopt_warm_start_mu_init, positive());
  c.ipopt_linear_solver = r.choice("ipopt_linear_solver", {"ldl", "mumps"}, "ldl") == "ldl"
                              ? LinearSolver::kLdl
                              : LinearSolver::kMumps;
  c.row_curvature = r.boolean("row_curvature", c.row_curvature);
  c.dynamics_curvature = r.boolean("dynamics_curvature", c.dynamics_curvature);
  c.warm_start = r.boolean("warm_start", c.warm_start);
  c.nash_certificate = r.choice("nash_certificate", {"final", "off"}, "final") == "final";
  c.certificate_tol = r.number("certificate_tol", c.certificate_tol, positive());
  BestResponseSettings& b = c.best_responses;
  b.max_rounds = static_cast<int>(r.integer("best_response_rounds", b.max_rounds, 0, 10000));
  b.tolerance = r.number("best_response_tol", b.tolerance, positive());
  if (b.max_rounds > 0 && !c.nash_certificate)
    r.error("best_response_rounds", "the best-response iteration needs nash_certificate: final");
  r.finish();
  return c;
}

FalconSettings falcon_settings(const FalconConfig& c) {
  FalconSettings s;
  s.scvx = c.scvx;
  s.ipopt.tol = c.ipopt_tol;
  s.ipopt.max_iter = c.ipopt_max_iter;
  s.ipopt.mehrotra = c.ipopt_mehrotra;
  s.ipopt.mu_init = c.ipopt_mu_init;
  s.ipopt.warm_start_mu_init = c.ipopt_warm_start_mu_init;
  s.ipopt.linear_solver = c.ipopt_linear_solver;
  s.proximal_weight = c.proximal_weight;
  s.row_curvature = c.row_curvature;
  s.dynamics_curvature = c.dynamics_curvature;
  s.warm_start = c.warm_start;
  return s;
}

IpoptOptions certificate_options(const FalconConfig& c) {
  IpoptOptions o;
  o.tol = c.certificate_tol;
  o.max_iter = c.ipopt_max_iter;
  return o;
}

}  // namespace wolf
