# Settings for the space games (scenarios/jamming.yaml,
# scenarios/sun_blocking.yaml). Everything not listed keeps the default of
# configs/default.yaml. How each value was chosen, with its measurements:
# docs/results.md, "Tuning of configs/space_games.yaml".
falcon:
  # Initial augmented-Lagrangian weight: the games' costs are O(10-100) per
  # knot, and a weight of that order lets the virtual controls absorb the
  # dynamics in the first iterations; 1e4 keeps the plan dynamically
  # feasible from the start.
  w_init: 1.0e4
  max_iterations: 300
  # The multipliers an update adopts are the last convex subproblem's own
  # (falcon.multiplier_update in configs/default.yaml) instead of SCvx*'s
  # residual update, whose w times the residuals' linearisation error is,
  # at the weights these games reach (1e7-1e8), noise of the multipliers'
  # own size that flips the jammer's step from one iteration to the next.
  # With it the weight may grow sooner: w grows on a multiplier update
  # while the infeasibility did not fall below 0.25 of its value at the
  # previous update (0 grows it on every update, as SCvx* does), and the
  # first trust radius is 0.3. Jamming WOLF, full pass, seeds 1-10: SCP
  # iterations per step median 22.5-26.5 -> 12-13, p90 59-63 -> 25-32 per
  # run (docs/results.md has the sweeps that chose these values); the
  # open-loop jamming pass converges in 2106 iterations instead of 1635
  # (docs/results.md, "Receding-horizon convergence").
  multiplier_update: subproblem
  feasibility_progress: 0.25
  r_init: 0.3
  # Each subproblem after an accepted step starts from the previous one's
  # primal-dual solution (falcon.warm_start in configs/default.yaml).
  warm_start: true
  # A cold subproblem (the first of a solve, or after a rejected step)
  # starts at the reference, which satisfies the trust region and the
  # linearised rows' slacks: a smaller initial barrier parameter than
  # Ipopt's 0.1 skips the centring it does not need (Ipopt iterations over
  # the jamming WOLF pass, seed 1, at 1e-3 / 1e-5 / 1e-6 / 1e-7: 10.3 /
  # 9.3 / 8.9 / 8.6 k; the sun-blocking game's first 600 s: 943 / 704 /
  # 626 / 608; docs/results.md).
  ipopt_mu_init: 1.0e-6
  # The multiplier-weighted curvature of the dynamics in the model
  # (falcon.dynamics_curvature in configs/default.yaml): the jamming game's
  # WOLF steps stall on the tube layer's dynamics without it.
  dynamics_curvature: true

receding_horizon:
  # Initial weight of every step: a step starts from the previous plan,
  # shifted and rolled out from the measured state, nearly feasible; a
  # higher starting weight keeps its first trust-region steps near
  # feasibility instead of trading it for cost.
  w_init: 1.0e5
  # Each step's first convex subproblem starts Ipopt from the previous
  # converged step's last subproblem solution (multipliers moved back by the
  # replan interval): a third fewer Ipopt iterations on the sun-blocking
  # game (docs/results.md, Performance).
  warm_start_subproblem: true

wolf:
  hessian_bounds:
    # Diagonal bound diag(h) >= Hess of the jammer's detection rate (per
    # second) around the nominal, by Gershgorin row sums, valid while the
    # separation stays above 100 m (the jamming game is played at 290-410 m:
    # /metrics/jamming/range_m shows it); every block the rate does not read is 0.
    # rate = k_rf d_ref^2 g_JT / d^2 + k_thr |F / m|_eps (scenarios/jamming.yaml)
    detection_budget:
      # k_thr / (m^2 eps_a) = 1 / (1e4 * 1e-4): the smoothed thrust norm's curvature.
      jammer.thrust_H_N: 1.0
      # Gain curvature |g_theta_theta| <= 1.74 beta (beta = 20.6 for 30 deg)
      # times 16 (theta ~ 4 |sigma|) times k_rf d_ref^2 / d^2 = 0.01 at 100 m,
      # plus the pointing-range cross terms: 6.5, rounded up.
      jammer.sigma_BN: 10.0
      # Range and line-of-sight curvature (6 k d_ref^2 / d^4 + |g_tt| / d^2)
      # plus the cross terms with the jammer's attitude: 0.5, rounded up.
      jammer.r_DC_H_m: 1.0
      target.r_DC_H_m: 1.0
      other: 0.0
      # The tightening's |grad rate| is smoothed on a tenth of the scale
      # h gamma by which the gradient can change in the tube (adds at most
      # 0.1 h gamma^2 per component): the rate's gradient vanishes at zero
      # thrust and on boresight, and the SCP stalls on those kinks while the
      # budget is active.
      gradient_smoothing: 0.1
