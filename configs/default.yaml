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
