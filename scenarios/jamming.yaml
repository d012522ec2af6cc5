# Stealthy co-orbital jamming game (the paper's first game).
#   wolf run scenarios/jamming.yaml --mode falcon -o jamming.h5
#
# A target spacecraft receives a ground-station command during a pass; a
# jammer nearby tries to drown it while keeping its own probability of
# detection below a bound. Both fly nonlinear relative motion about the chief
# and rigid-body attitude (MRPs); conventions as in scenarios/formation_demo.yaml.
#
# Geometry: an equatorial 500 km chief and a station on the equator at
# longitude 0. With the Greenwich angle 0 at t = 0 and the chief 17.8 deg
# behind the station (true anomaly -17.8 deg), the chief passes overhead at
# t = 300 s; the station stays above the horizon over the whole 600 s game.

name: jamming
description: Jammer versus target during a ground-station pass, under a detection bound.
duration_s: 600.0
config: ../configs/space_games.yaml  # what this game is tuned with (--config overrides it)

chief:
  semi_major_axis_m: 6878137.0    # 500 km altitude
  eccentricity: 0.0
  inclination_deg: 0.0            # equatorial: the station lies in the orbit plane
  raan_deg: 0.0
  arg_periapsis_deg: 0.0
  true_anomaly_deg: -17.8         # (n - omega_E) x 300 s behind the station: overhead at 300 s

game:
  dt_s: 10.0                      # 60 knots; slews and ~0.1 m/s manoeuvres resolve at 10 s
  continuous_time_eps: 1.0e-3     # m^3 s per interval of keep-out violation
  continuous_time_substeps: 2
  constraints:
    - type: keep_out
      players: [target, jammer]
      radius_m: 20.0              # collision avoidance, well below the jamming ranges
      continuous_time: true
  jamming:
    target: target
    jammer: jammer
    ground_station:
      latitude_deg: 0.0
      longitude_deg: 0.0
      altitude_m: 0.0
      gmst_at_epoch_deg: 0.0      # Greenwich sidereal angle at t = 0
    g_min: 0.01                   # side-lobe floor, -20 dB
    target_beamwidth_deg: 60.0    # wide telemetry/command antenna
    jammer_beamwidth_deg: 30.0    # directional jamming antenna
    target_boresight_B: [-1.0, 0.0, 0.0]  # antenna on the -x face: the pass then needs attitudes
                                          # within +-86 deg of N, well inside |sigma| <= 2 (planning)
    jammer_boresight_B: [1.0, 0.0, 0.0]
    sigma_r_dB: 20.0              # unjammed link margin S0/N0
    d_eq_m: 300.0                 # jamming power equals the signal's at 300 m, both on boresight
    d_eps_m: 1.0                  # smoothing of the range in d_eps^2 = d^2 + eps^2
    sinr_weight: 0.05             # cost per unit (linear) SINR per second
    detection:
      rf_rate_at_ref_per_s: 0.01  # intercept rate at 100 m with the jammer pointed at the target
      ref_range_m: 100.0
      thruster_rate_per_m_s2_s: 1.0  # 0.01 /s at full thrust (1 N on 100 kg)
      eps_accel_m_s2: 1.0e-4      # smoothing of |a|
      p_bar: 0.3                  # Lambda(T) <= -ln(1 - 0.3) = 0.357

# Truth-simulation disturbance (the paper's runs): in each 10 s interval a
# random direction per control block, magnitude up to 3 % of the applied
# thrust and torque; drawn from --seed.
disturbance:
  fraction_of_control: 0.03
  interval_s: 10.0
  process: random            # random (uniform in the ball) | worst_case (on the bound)

agents:
  - name: target
    model: spacecraft
    mass_kg: 100.0
    inertia_kg_m2: [[10.0, 0.0, 0.0], [0.0, 12.0, 0.0], [0.0, 0.0, 8.0]]
    thrust_max_N: 1.0
    torque_max_N_m: 0.1
    initial_state:
      r_DC_H_m: [0.0, 0.0, 0.0]     # on the chief's orbit
      v_DC_H_m_s: [0.0, 0.0, 0.0]
      sigma_BN: [0.0, 0.0, -0.3909] # body -x towards the station at t = 0 (-85.4 deg about N z)
      omega_BN_B_rad_s: [0.0, 0.0, 0.005]  # roughly the line-of-sight rate of the pass
    cost:
      - type: control_effort        # 0.5 u' diag(w) u per second
        weights: [1.0, 1.0, 1.0, 100.0, 100.0, 100.0]

  - name: jammer
    model: spacecraft
    mass_kg: 100.0
    inertia_kg_m2: [[10.0, 0.0, 0.0], [0.0, 12.0, 0.0], [0.0, 0.0, 8.0]]
    thrust_max_N: 1.0
    torque_max_N_m: 0.1
    initial_state:
      r_DC_H_m: [-150.0, 250.0, 20.0]   # below and ahead of the target, on its side of the station
      v_DC_H_m_s: [0.0, 0.1661, 0.0]    # -2 n x: no secular along-track drift (CW)
      sigma_BN: [0.0, 0.0, 0.0]
      omega_BN_B_rad_s: [0.0, 0.0, 0.0]
    cost:
      - type: control_effort
        weights: [1.0, 1.0, 1.0, 100.0, 100.0, 100.0]
