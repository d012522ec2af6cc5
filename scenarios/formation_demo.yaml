# WOLF scenario: two spacecraft near a chief in a 500 km sun-synchronous LEO.
# A first example: each agent flies a few minutes of scripted thrust and
# torque, then coasts. Run it with
#   wolf run scenarios/formation_demo.yaml -o formation_demo.h5
#
# Conventions (SI units throughout, units in key names):
#   Hill frame H: x radial (away from the Earth), y along-track, z orbit normal.
#   r_DC_H_m / v_DC_H_m_s: position and velocity of the spacecraft (deputy D)
#     relative to the chief C, in H components, velocity as seen in H.
#   sigma_BN: MRPs of the body frame B relative to the inertial frame N, |sigma| <= 1.
#   omega_BN_B_rad_s: body angular velocity in B components.
#   thrust_H_N: thrust force in H components; torque_B_N_m: reaction-wheel torque in B.
#   Control limits are on the Euclidean norm of each vector.

name: formation_demo
description: Inspector and target near a 500 km chief, scripted manoeuvres then coasting.
duration_s: 600.0

chief:
  mu_m3_s2: 3.986004418e14        # Earth's gravitational parameter (EGM96)
  semi_major_axis_m: 6878137.0    # 500 km altitude over the equatorial radius
  eccentricity: 0.0               # circular; elliptic chiefs are supported (0 <= e < 1)
  inclination_deg: 97.4           # sun-synchronous at 500 km
  raan_deg: 0.0
  arg_periapsis_deg: 0.0
  true_anomaly_deg: 0.0           # at t = 0

agents:
  - name: inspector
    model: spacecraft
    mass_kg: 100.0
    inertia_kg_m2: [[10.0, 0.0, 0.0], [0.0, 12.0, 0.0], [0.0, 0.0, 8.0]]
    thrust_max_N: 1.0
    torque_max_N_m: 0.1
    initial_state:
      r_DC_H_m: [0.0, -200.0, 0.0]        # 200 m behind the chief
      v_DC_H_m_s: [0.0, 0.0, 0.0]
      sigma_BN: [0.0, 0.0, 0.0]
      omega_BN_B_rad_s: [0.0, 0.0, 0.0]
    schedule:                              # zero-order-hold segments, zero elsewhere
      - {t_start_s: 0.0, t_end_s: 60.0, thrust_H_N: [0.0, 0.5, 0.0], torque_B_N_m: [0.0, 0.0, 0.02]}
      - {t_start_s: 60.0, t_end_s: 120.0, torque_B_N_m: [0.0, 0.0, -0.02]}
      - {t_start_s: 240.0, t_end_s: 300.0, thrust_H_N: [0.0, -0.5, 0.0]}

  - name: target
    model: spacecraft
    mass_kg: 120.0
    inertia_kg_m2: [[15.0, 0.5, 0.0], [0.5, 14.0, 0.0], [0.0, 0.0, 11.0]]
    thrust_max_N: 1.0
    torque_max_N_m: 0.1
    initial_state:
      r_DC_H_m: [50.0, 100.0, 20.0]
      v_DC_H_m_s: [0.0, -0.1107, 0.0]      # -2 n x: no along-track drift (CW)
      sigma_BN: [0.1, 0.0, 0.0]
      omega_BN_B_rad_s: [0.0, 0.0011, 0.05]
    schedule:
      - {t_start_s: 30.0, t_end_s: 90.0, thrust_H_N: [0.3, 0.0, -0.3], torque_B_N_m: [0.01, 0.0, 0.0]}
