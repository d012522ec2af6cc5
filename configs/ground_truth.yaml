# Tight FALCON tolerances for reproducing closed-form answers (the LQ games'
# stacked-KKT equilibrium to 1e-6 relative). With the SCvx* defaults of
# configs/default.yaml the LQ plan matches to about 1.3e-6 relative: the
# virtual controls leave dynamics defects up to eps_feas.
falcon:
  eps_opt: 1.0e-10
  eps_feas: 1.0e-9
  ipopt_tol: 1.0e-11
  max_iterations: 300
  certificate_tol: 1.0e-10
