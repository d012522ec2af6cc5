# WOLF config: how a scenario is computed. Every key is optional; the values
# below are the built-in defaults (used when no --config is given).
# Override any of them on the command line, e.g. --set integrator.rtol=1e-10.

integrator:
  # CVODE linear multistep method of the truth simulation: adams (non-stiff,
  # fixed-point iteration, no Jacobian; fastest for orbital dynamics) or bdf
  # (stiff, Newton with a dense difference-quotient Jacobian).
  method: adams
  # Relative tolerance of CVODE's local error test (allowed 1e-14 .. 1e-2).
  rtol: 1.0e-9
  # Absolute tolerance, the same for every state component (SI units: m, m/s,
  # rad/s, and 1 for MRPs), > 0.
  atol: 1.0e-9
  # Most internal steps CVODE may take between two outputs before it gives up
  # with "too_much_work" (the run then fails with exit status 1).
  max_steps: 100000

output:
  # Interval of the recorded truth samples in seconds (> 0); the final time is
  # always recorded as well.
  dt_s: 1.0

falcon:
  # FALCON (--mode falcon): sequential convexification with the SCvx* trust
  # region and augmented Lagrangian (Oguri 2023 defaults).
  # Stop when the merit changes by at most eps_opt (absolute) on a candidate
  # whose infeasibility chi = |[dynamics defects; positive parts of the
  # nonconvex rows]|_2 is at most eps_feas. Keep eps_opt above the
  # subproblem's interior-point accuracy (~1e-7 for games with many rows).
  eps_opt: 1.0e-5
  eps_feas: 1.0e-5
  max_iterations: 100        # SCP iterations; then the status is max_iterations
  # Acceptance ratio rho = actual / predicted merit reduction:
  rho0: 0.0                  # accept the step when rho >= rho0
  rho1: 0.25                 # shrink the trust region when rho < rho1
  rho2: 0.7                  # grow it when rho >= rho2
  alpha1: 2.0                # shrink factor (> 1)
  alpha2: 3.0                # growth factor (> 1)
  # Trust region |x - xbar|_j <= r scale_j on states (scale: 10 m, 0.1 m/s,
  # 0.1, 0.01 rad/s for spacecraft; 1 for other models).
  r_init: 0.1
  r_min: 1.0e-8
  r_max: 10.0
  # Augmented-Lagrangian weight w and multipliers: on an accepted step with
  # |dJ| < delta: lambda += w g, mu = max(0, mu + w h), w = min(beta w, w_max);
  # delta = |dJ| the first time, then gamma delta.
  w_init: 100.0
  w_max: 1.0e8
  beta: 2.0
  gamma: 0.9
  # Proximal term (proximal_weight / 2) |z - zbar|^2 added to each player's
  # convexified cost (states in trust-region scale units, controls raw). It
  # damps the simultaneous best responses of strongly coupled (zero-sum-like)
  # games and does not move the equilibrium; 0 is FALCON as published.
  proximal_weight: 0.0
  # Ipopt on each convex subproblem.
  ipopt_tol: 1.0e-8
  ipopt_max_iter: 500
  ipopt_mehrotra: false      # Mehrotra predictor-corrector
  # Nash certificate after the solve: final (each player's own nonlinear
  # problem with the others fixed, solved by Ipopt from the equilibrium) or off.
  nash_certificate: final
  certificate_tol: 1.0e-8

receding_horizon:
  # --mode falcon-rh: every replan_interval_s the truth state is measured and
  # the game is solved over the next horizon_s (capped at the scenario's end),
  # warm-started from the previous plan shifted in time; the plan is flown
  # until the next replan. Both must be whole numbers of game.dt_s. A step
  # that does not converge flies the previous plan, shifted (recorded as a
  # fallback in /solver/steps).
  horizon_s: 30.0            # the paper's look-ahead
  replan_interval_s: 10.0
