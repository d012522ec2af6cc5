# Two planar double integrators swap sides; straight lines would collide, so
# a shared keep-out constraint (enforced in continuous time) makes them
# negotiate a generalized Nash equilibrium.
#   wolf run scenarios/crossing_game.yaml --mode falcon -o crossing.h5
# Joint state: [position_m (2), velocity_m_s (2)] of a, then of b; costs
# follow the LQ convention of scenarios/lq_game.yaml.

name: crossing_game
description: Shared keep-out constraint between two crossing double integrators.
duration_s: 10.0

game:
  dt_s: 0.5
  # Between knots the players may enter the keep-out by at most 5 cm: each
  # interval's integral of max(0, r_min - |p_a - p_b|)^3 is kept below the
  # bound that depth gives for their 2 + 2 m/s^2 (9.0e-6 m^3 s).
  continuous_time_depth_m: 0.05
  continuous_time_substeps: 4
  constraints:
    - type: keep_out
      players: [a, b]
      radius_m: 1.0
      continuous_time: true

agents:
  - name: a
    model: double_integrator
    dim: 2
    accel_max_m_s2: 2.0
    initial_state: {position_m: [-3.0, 0.05], velocity_m_s: [0.0, 0.0]}
    cost:
      - type: quadratic
        Q:  [[0.1,0,0,0,0,0,0,0],[0,0.1,0,0,0,0,0,0],[0,0,0,0,0,0,0,0],[0,0,0,0,0,0,0,0],
             [0,0,0,0,0,0,0,0],[0,0,0,0,0,0,0,0],[0,0,0,0,0,0,0,0],[0,0,0,0,0,0,0,0]]
        R:  [[1, 0], [0, 1]]
        Qf: [[20,0,0,0,0,0,0,0],[0,20,0,0,0,0,0,0],[0,0,20,0,0,0,0,0],[0,0,0,20,0,0,0,0],
             [0,0,0,0,0,0,0,0],[0,0,0,0,0,0,0,0],[0,0,0,0,0,0,0,0],[0,0,0,0,0,0,0,0]]
        x_ref: [3, 0, 0, 0, 0, 0, 0, 0]

  - name: b
    model: double_integrator
    dim: 2
    accel_max_m_s2: 2.0
    initial_state: {position_m: [3.0, -0.05], velocity_m_s: [0.0, 0.0]}
    cost:
      - type: quadratic
        Q:  [[0,0,0,0,0,0,0,0],[0,0,0,0,0,0,0,0],[0,0,0,0,0,0,0,0],[0,0,0,0,0,0,0,0],
             [0,0,0,0,0.1,0,0,0],[0,0,0,0,0,0.1,0,0],[0,0,0,0,0,0,0,0],[0,0,0,0,0,0,0,0]]
        R:  [[1, 0], [0, 1]]
        Qf: [[0,0,0,0,0,0,0,0],[0,0,0,0,0,0,0,0],[0,0,0,0,0,0,0,0],[0,0,0,0,0,0,0,0],
             [0,0,0,0,20,0,0,0],[0,0,0,0,0,20,0,0],[0,0,0,0,0,0,20,0],[0,0,0,0,0,0,0,20]]
        x_ref: [0, 0, 0, 0, -3, 0, 0, 0]
