# Settings for the space games (scenarios/jamming.yaml,
# scenarios/sun_blocking.yaml). Everything not listed keeps the default of
# configs/default.yaml.
falcon:
  # The games' costs are O(10-100) per knot: with the SCvx* default w_init of
  # 100 the virtual controls absorb the dynamics in the first iterations
  # (infeasibility 0.45 at iteration 6 of the 300 s jamming game), and the
  # small trust region then needed takes hundreds of iterations to restore
  # feasibility. Starting the weight at 1e4 keeps the plan dynamically
  # feasible from the start.
  w_init: 1.0e4
  max_iterations: 300
  # FALCON's weight schedule: w grows on a multiplier update only while the
  # infeasibility did not fall below 0.75 of its previous value. Growing it
  # on every update (SCvx*, 0) drives w to w_max while the multipliers are
  # still converging; (w/2)|g|^2 of the second-order defects then dominates
  # the merit and the trust region collapses. Jamming over 60 s with
  # game.jamming.detection.p_bar=0.02: 52 SCP iterations at 0.75, 96 at 0.5,
  # 178 at 0.
  feasibility_progress: 0.75
  # Each subproblem after an accepted step starts from the previous one's
  # primal-dual solution (falcon.warm_start in configs/default.yaml).
  warm_start: true
  # The multiplier-weighted curvature of the dynamics in the model
  # (falcon.dynamics_curvature in configs/default.yaml): the jamming game's
  # WOLF steps stall on the tube layer's dynamics without it; sun-blocking
  # converges either way and pays about 16 % per step for it
  # (docs/results.md, "WOLF").
  dynamics_curvature: true

receding_horizon:
  # A step starts from the previous plan, shifted and rolled out from the
  # measured state: nearly feasible (infeasibility ~3e-4 in the jamming
  # game). At w = 1e4 its first trust-region steps trade that feasibility for
  # cost (2.7e-2 by iteration 16) and the weight then climbs to 4e7 while the
  # trust region crawls back. A higher starting weight keeps the steps near
  # feasibility. WOLF, jamming full pass (seed 1; SCP iterations median, sum,
  # steps at the limit) and sun-blocking first 600 s (median iterations):
  #   w_init 1e4: jamming 118.5, 7511, 9;  sun-blocking 3
  #   w_init 1e5: jamming 58, 6150, 8;     sun-blocking 3
  #   w_init 1e6: jamming 52.5, 4942, 5;   sun-blocking 3.5
  #   w_init 1e7: jamming 48, 4370, 3;     sun-blocking 4
  # 1e5 serves both games (P_det and the sun-blocking story unchanged).
  w_init: 1.0e5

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
      # The tightening's |grad rate| is smoothed on a tenth of the scale h
      # gamma by which the gradient can change in the tube (adds at most
      # 0.1 h gamma^2 per component): the rate's gradient vanishes at zero
      # thrust and on boresight, and the SCP stalls on those kinks while the
      # budget is active (full pass, seed 1: 53 of 60 steps at the iteration
      # limit and P_det 0.31 > 0.3 without it; 12 steps and P_det 0.26 with it).
      gradient_smoothing: 0.1
