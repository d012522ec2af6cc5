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
  # true: each agent's plant receives its input u + d clipped to the actuator
  # limits (thrust_max_N, torque_max_N_m, accel_max_m_s2). Off by default:
  # the unclipped input is what the truth audits (/metrics/constraints rows
  # thrust_bound_<agent>, torque_bound_<agent>, accel_bound_<agent>).
  saturate_inputs: false

output:
  # Interval of the recorded truth samples in seconds (> 0); the final time is
  # always recorded as well.
  dt_s: 1.0
  # The constraint accounting (/metrics/constraints) samples the truth at
  # least this often (s, > 0), between the recorded samples too: a keep-out
  # dip between two recorded samples is seen whatever dt_s is.
  check_dt_s: 0.1

falcon:
  # FALCON (--mode falcon): sequential convexification with the SCvx* trust
  # region and augmented Lagrangian (Oguri 2023 defaults unless noted).
  # Stop when the convex model, minimised with the trust region not binding,
  # predicts a merit reduction of at most eps_opt (absolute: the reference is
  # stationary, a Nash-gap measure of the convexified game) on a candidate
  # whose infeasibility chi = |[dynamics defects; positive parts of the
  # nonconvex rows]|_2 is at most eps_feas. A Nash gap is about |multiplier|
  # x chi: tighten eps_feas for gaps far below the costs' scale
  # (configs/ground_truth.yaml). Every row at a knot and every integral row
  # is planned eps_feas inside its bound, so a converged plan keeps the
  # constraints as written.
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
  # The weight grows on a multiplier update only while chi did not fall below
  # feasibility_progress times its value at the previous update: 0 grows it
  # on every update (SCvx*), 0.75 is FALCON's schedule (configs/
  # space_games.yaml has the measurements). When the model is stationary but
  # chi > eps_feas (the penalty too weak for the point), the multipliers are
  # updated at once; a game whose chi stays within 1 % over three multiplier
  # updates in a row at w_max (and above 10 eps_feas) is reported infeasible.
  feasibility_progress: 0.0
  # How a multiplier update moves the multipliers: residual (SCvx*: lambda
  # += w g, mu = max(0, mu + w h) with the nonlinear residuals at the
  # reference) or subproblem (the last convex subproblem's own multipliers,
  # as SQP takes them: its dynamics rows' lambda + w xi* and its rows' nu*).
  # They differ by w times the residuals' linearisation error, which at a
  # large weight is noise of the multipliers' own size; at a fixed point
  # they agree (docs/method.md, "The multiplier update").
  multiplier_update: residual
  # Proximal term (proximal_weight / 2) |z - zbar|^2 added to each player's
  # convexified cost (states in trust-region scale units, controls raw). It
  # damps the simultaneous best responses of strongly coupled (zero-sum-like)
  # games and does not move the equilibrium; 0 is FALCON as published.
  proximal_weight: 0.0
  # Second-order information of the penalised nonconvex rows: each row's
  # curvature, weighted by its augmented-Lagrangian multiplier estimate
  # mu + w max(0, c), enters the players' own-block Hessians by its positive
  # semidefinite part (SQP's Lagrangian Hessian). Without it the linearised
  # rows see no curvature and the trust region stalls near the minimum of a
  # convex term of an active row (the jamming game with its detection budget
  # binding over 120 s: infeasibility 1.3e-4 after 300 iterations without it,
  # 2.7e-7 with it). Vanishes at a fixed point; false is FALCON as published.
  row_curvature: true
  # The same for the dynamics: the penalty's second-order change through the
  # defects, -(1/2) d' Hess(nu' F) d with nu = lambda + w xi, by its PSD part
  # in each player's own block (forward differences of the RK4 step's
  # weighted gradient: one per state and control per knot and SCP iteration). The
  # tube layer's Phi' = -alpha Phi + D(|u|) is bilinear and holds a smoothed
  # norm; without this term the receding-horizon steps of the jamming game
  # stall on it. Vanishes at a fixed point; false is FALCON as published.
  dynamics_curvature: false
  # Start each convex subproblem after an accepted SCP step from the previous
  # subproblem's primal-dual solution (Ipopt's warm start, barrier parameter
  # ipopt_warm_start_mu_init, bound pushes 1e-6); cold after a rejected step
  # or a failed subproblem (measured: warm there saves 5 % of Ipopt
  # iterations and no time). Same equilibria to the subproblem tolerance,
  # fewer Ipopt iterations (docs/results.md, "Performance").
  warm_start: false
  # Ipopt on each convex subproblem.
  ipopt_tol: 1.0e-8
  ipopt_max_iter: 500
  ipopt_mehrotra: false      # Mehrotra predictor-corrector
  # Barrier parameter a cold subproblem starts from (Ipopt's mu_init), and a
  # warm-started one: the previous solution is near the end of a nearby
  # problem's central path, so about ipopt_tol / 10 (> 0 each).
  ipopt_mu_init: 0.1
  ipopt_warm_start_mu_init: 1.0e-9
  # Factorisation of the convex subproblems' KKT systems in Ipopt: ldl
  # (WOLF's fixed-pattern sparse LDL' without pivoting, analysed once per
  # subproblem, through Ipopt's MA27 interface; about three times faster, the
  # same iterates) or mumps. The Nash certificate's nonconvex problems always
  # use MUMPS.
  ipopt_linear_solver: ldl
  # Nash certificate after the solve: final (each player's own nonlinear
  # problem with the others fixed, solved by Ipopt from the equilibrium) or off.
  nash_certificate: final
  certificate_tol: 1.0e-8
  # Best-response iteration after the certificate (--mode falcon; needs the
  # certificate): up to best_response_rounds times, the player with the
  # largest relative Nash gap above best_response_tol moves to its best
  # response (Ipopt's solve of its own problem in the certificate), the
  # others held, and the new point is certified again. It ends certified
  # (every gap within the tolerance), stuck (no best response to take) or at
  # the round limit; /solver/best_responses records each move. A diagnostic
  # of FALCON's fixed point: the plan flown stays FALCON's. 0: none.
  best_response_rounds: 0
  best_response_tol: 1.0e-6

receding_horizon:
  # --mode falcon-rh and --mode wolf: every replan_interval_s the truth state
  # is measured and the game is solved over the next horizon_s (capped at the
  # scenario's end), warm-started from the previous plan's controls shifted
  # in time and rolled out from the measured state; the plan is flown until
  # the next replan. Both must be whole numbers of game.dt_s. A step flies
  # its plan when FALCON converged, or stopped at falcon.max_iterations on an
  # iterate within falcon.eps_feas of the dynamics and every constraint;
  # otherwise it flies the previous plan, shifted (a fallback in
  # /solver/steps).
  # Whole-game budgets (integral constraints such as the jammer's detection
  # budget) are paced: a look-ahead may spend the share of what the truth has
  # left that its length is of the game still to play, so a plan that spends
  # its share leaves the next step the same rate; the last look-ahead may
  # spend all that is left.
  horizon_s: 30.0            # the paper's look-ahead
  replan_interval_s: 10.0
  # off, or every_step: certify each step's plan (each player's own problem
  # from the plan, falcon.certificate_tol) and record the largest relative
  # Nash gap in /solver/steps (column nash_gap_relative; NaN when off).
  nash_certificate: off
  # true: every step's SCP iteration log in /solver/step_iterations (the
  # columns of /solver/iterations after a leading step index).
  iteration_log: false
  # w_init: the steps' initial augmented-Lagrangian weight (> 0); unset, the
  # steps start at falcon.w_init like an open-loop solve.
  # true: each step starts its augmented Lagrangian from the previous step's
  # multipliers when that step converged, moved back by the replan interval
  # (a budget binding at every step is then not relearnt from zero), at
  # carried_weight_fraction of its final weight (not below the steps' w_init).
  warm_multipliers: true
  carried_weight_fraction: 0.01
  # true: each step's first convex subproblem starts from the previous
  # converged step's last subproblem solution, its multipliers moved back by
  # the replan interval (Ipopt's warm start), instead of cold.
  warm_start_subproblem: false
  # A step that FALCON finds locally infeasible while a paced budget applies
  # is solved once more with that budget's share times borrow_factor (at most
  # what is left): the pace is a planning device, the budget is the game's.
  # In the jamming game a jammer caught mid-slew cannot stop inside its share
  # once the tube's reserve is counted (docs/results.md). 1: never borrow.
  borrow_factor: 2.0

wolf:
  # --mode wolf (the default for scenarios with a game): the receding-horizon
  # loop above on WOLF's tube game. Every player gets per sliding pair j
  # (position-like p_j with velocity-like v_j: r with v, sigma_BN with
  # omega_BN_B) a boundary layer |s_j| <= Phi_j, s_j = v~_j + lambda p~_j,
  # planned with the trajectory: Phi' = -alpha Phi + D(u*) + eta, alpha' = v.
  # D bounds the truth disturbance (scenario 'disturbance': a fraction of the
  # applied control). The sliding-mode ancillary controller keeps the true
  # error in the layer. The errors are bounded per pair: for positions whose
  # rate is the velocity (r with v) by a planning state integrated with the
  # tube, P' = -lambda P + Phi, P = 0 at the start of a plan (|r~| <= P,
  # |v~| <= Phi + lambda P, exact); for the MRP by a planning state
  # Gamma >= |sigma - sigma*| from a comparison lemma (|omega~| <= Phi +
  # lambda Gamma; docs/method.md). Every constraint is tightened by
  #   C + |grad C|' gamma + (1/2) sum_j h_j gamma_j^2 <= 0,
  # keep-outs also by what the nominal can dip between knots, and the
  # control bounds by the controller's worst correction.
  lambda_translation_1_s: 0.1   # sliding slopes [1/s]
  lambda_rotation_1_s: 0.1
  # Cutoff frequency bounds [1/s]: alpha_max must not exceed the lambdas
  # (the layer may not shrink faster than the errors decay) and
  # alpha_max * game.dt_s must not exceed 1 (the tube's RK4 step stays
  # accurate).
  alpha_min_1_s: 0.01
  alpha_max_1_s: 0.1
  alpha_initial_1_s: 0.1        # at the first plan; later plans carry it on
  v_max_1_s2: 1.0e-3            # |alpha'| bound
  # Layer width at the start of every plan (the error is zero there, each
  # plan starting at the measured state) [m/s, rad/s]; at least eta / alpha_max.
  phi_initial_translation_m_s: 1.0e-4
  phi_initial_rotation_rad_s: 1.0e-4
  # eta: the layer's attraction margin [m/s^2, rad/s^2] (> 0: strict invariance).
  eta_translation_m_s2: 1.0e-6
  eta_rotation_rad_s2: 1.0e-6
  v_weight: 1.0                 # cost 0.5 v_weight v^2 per second on the tube control
  # The controller's correction bound uses the largest |Jacobian| of the pair
  # dynamics over reference states: each agent's initial state and, for
  # spacecraft, |sigma_BN| = 1 along each axis and body rates up to
  # rate_bound_rad_s along each axis; times this margin (>= 1). The run
  # summary reports the largest true body rate against the bound.
  coupling_margin: 1.5
  rate_bound_rad_s: 0.2
  # planned_disturbance_fraction: the disturbance fraction the tubes are
  # sized for, in [0, 1); unset, the scenario's disturbance.fraction_of_control.
  # Set it below the flown one to see the truth audit flag the broken bounds.
  # Hessian bounds per constraint name: a number (H_max on every component,
  # the paper's theorem) or a map of PLAYER.BLOCK: h with 'other' for the
  # rest (a diagonal bound diag(h) >= Hess C). Keep-outs have a computed
  # bound (2 / (radius / 2), valid while each position bound stays below a
  # quarter of the radius); every other constraint needs an entry here
  # (configs/space_games.yaml has the jamming game's detection budget). A
  # map may add gradient_smoothing: kappa in [0, 1] (default 0, the theorem's
  # |grad C|): sqrt(g^2 + (kappa h gamma)^2) instead, at most kappa h gamma^2
  # more per component, differentiable where a gradient component vanishes.
  hessian_bounds: {}

limits:
  # The largest run accepted; a run beyond one is refused at validation (exit
  # 2, located at duration_s), so that a typo such as output.dt_s: 1e-6 does
  # not run for hours and fill memory. Raise them for a run that large.
  # duration_s / min(output.dt_s, output.check_dt_s):
  max_output_samples: 1000000
  # duration_s / game.dt_s:
  max_game_intervals: 100000
  # duration_s / disturbance.interval_s:
  max_disturbance_draws: 10000000
