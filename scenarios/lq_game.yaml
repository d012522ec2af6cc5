# Canonical two-player LQ game: the solver's ground truth.
#   wolf run scenarios/lq_game.yaml --mode falcon -o lq.h5
#
# Convention (the same for every LQ game):
#   joint state x = [x_pursuer; x_evader] (players stacked in file order),
#   x_{k+1} = one RK4 step of xdot = A x + B u with u held over [t_k, t_k+1),
#   J_i = sum_{k=0}^{K-1} dt (0.5 (x_k - x_ref)' Q_i (x_k - x_ref) + 0.5 u_ik' R_i u_ik)
#         + 0.5 (x_K - x_ref)' Qf_i (x_K - x_ref),
#   with K = duration_s / game.dt_s. Q, Qf act on the joint state, R on the
#   player's own control. The open-loop Nash equilibrium solves the stacked
#   stationarity conditions of all players (tests/support/lq_games.hpp).
#
# Pursuer (1-D double integrator) chases the evader, which heads for x = 3.

name: lq_game
description: Two-player pursuit LQ game with a closed-form open-loop Nash equilibrium.
duration_s: 5.0

game:
  dt_s: 0.25

agents:
  - name: pursuer
    model: linear
    A: [[0, 1], [0, 0]]
    B: [[0], [1]]
    x0: [0.0, 0.0]
    cost:
      - type: quadratic
        # 0.5 (p_pursuer - p_evader)^2
        Q:  [[1, 0, -1, 0], [0, 0, 0, 0], [-1, 0, 1, 0], [0, 0, 0, 0]]
        R:  [[0.5]]
        Qf: [[5, 0, -5, 0], [0, 0, 0, 0], [-5, 0, 5, 0], [0, 0, 0, 0]]

  - name: evader
    model: linear
    A: [[0, 1], [0, 0]]
    B: [[0], [1]]
    x0: [1.0, 0.5]
    cost:
      - type: quadratic
        Q:  [[0, 0, 0, 0], [0, 0, 0, 0], [0, 0, 2, 0], [0, 0, 0, 0.1]]
        R:  [[1.0]]
        Qf: [[0, 0, 0, 0], [0, 0, 0, 0], [0, 0, 10, 0], [0, 0, 0, 1]]
        x_ref: [0, 0, 3, 0]
