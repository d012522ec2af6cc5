# FALCON settings for the space games (scenarios/jamming.yaml,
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
