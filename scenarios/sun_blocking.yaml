# Sun-blocking game (the paper's second game).
#   wolf run scenarios/sun_blocking.yaml --mode falcon -o sun_blocking.h5
#
# A blocker carrying an opaque disk tries to shade a target's two solar
# wings and drain its battery into safe mode; the target keeps its arrays on
# the Sun and dodges, paying for every manoeuvre with thrust power.
#
# Geometry: a dawn-dusk polar chief (i = 90 deg, RAAN 0) with the Sun along the
# orbit normal (right ascension 270 deg, declination 0): never eclipsed, and the
# Sun stays on the Hill frame's +z axis. The target starts inertially fixed
# with its array normal (body x) on the Sun; the blocker starts 30 m sunward
# with its disk facing the Sun, so the target starts fully shaded (the disk's
# umbra is R_B / tan(rho_sun) = 645 m long).
#
# Reading of the paper's power law (see lib/games/sun_blocking/include/wolf/games/sun_blocking/model.hpp): kappa_plus,
# kappa_minus are each wing's area-averaged occlusion in [0, 1] and A_p is ONE
# wing's area, so full shade gives no power.

name: sun_blocking
description: Blocker shading a target's solar wings to force it into safe mode.
duration_s: 2850.0
config: ../configs/space_games.yaml  # what this game is tuned with (--config overrides it)

chief:
  semi_major_axis_m: 6878137.0    # 500 km altitude
  eccentricity: 0.0
  inclination_deg: 90.0           # polar, dawn-dusk with the Sun below
  raan_deg: 0.0
  arg_periapsis_deg: 0.0
  true_anomaly_deg: 0.0

game:
  dt_s: 10.0                      # the 30 s look-ahead in 3 knots; alpha_max dt <= 1 for the tubes
  continuous_time_eps: 1.0e-8     # m^3 s per interval: keeps dips into the keep-out between knots ~1 mm
  continuous_time_substeps: 2
  constraints:
    - type: keep_out
      players: [blocker, target]
      radius_m: 10.0              # disk (3 m) and wings (2.5 m span) never touch
      continuous_time: true
  sun_blocking:
    blocker: blocker
    target: target
    sun:
      right_ascension_deg: 270.0  # along the orbit normal of (i = 90, RAAN = 0)
      declination_deg: 0.0
      angular_radius_deg: 0.2666  # the solar disk at 1 au
      irradiance_W_m2: 1361.0     # solar constant
      quadrature_rings: 1         # 7 rays: centre + 6 at 0.75 of the radius (the outer annulus' middle; weights sum to 1)
    disk_radius_m: 3.0            # deployable shade
    disk_normal_B: [1.0, 0.0, 0.0]
    eps_ray: 1.0e-3               # regularises rays parallel to the disk
    delta_lambda_m: 0.5           # sigmoid width of "disk in front of the point" [m]
    delta_R_m: 1.2                # edge softness: sigmoid in (R_B^2 - rho^2) / delta_R^2; 9 / 1.44 = 6.25
                                  # at the centre, so a centred array is fully shaded (kappa 0.998)
    wing_inner_m: 0.5             # wings from 0.5 m to 1.5 m off the body, 1 m wide
    wing_length_m: 1.0
    wing_width_m: 1.0
    wing_points_y: 2              # 2 x 2 midpoint quadrature per wing
    wing_points_z: 2
    efficiency: 0.3               # triple-junction cells
    eps_cos: 0.05                 # smoothing of the positive part of the array cosine
    bus_power_W: 150.0            # avionics, heaters, payload standby
    thrust_power_max_W: 100.0     # electric power drawn at full thrust
    eps_thrust_N: 1.0e-3
    power_weight: 0.01            # cost per watt per second
    battery:
      capacity_J: 675000.0        # 187 Wh
      initial_soc: 0.6
      safe_mode_soc: 0.2          # below this the target goes into safe mode (disabled)
      clamp_width_J: 1000.0       # smoothing of the full-charge clamp

# Truth-simulation disturbance (the paper's runs): in each 10 s interval a
# random direction per control block, magnitude up to 3 % of the applied
# thrust and torque; drawn from --seed.
disturbance:
  fraction_of_control: 0.03
  interval_s: 10.0
  process: random            # random (uniform in the ball) | worst_case (on the bound)

agents:
  - name: blocker
    model: spacecraft
    mass_kg: 100.0
    inertia_kg_m2: [[20.0, 0.0, 0.0], [0.0, 12.0, 0.0], [0.0, 0.0, 12.0]]  # disk adds roll inertia
    thrust_max_N: 1.0
    torque_max_N_m: 0.1
    initial_state:
      r_DC_H_m: [0.4, 0.3, 30.0]        # 30 m sunward (+z_H), slightly off the axis: the
                                        # symmetric start is a stationary point (a saddle)
      v_DC_H_m_s: [0.0, 0.0, 0.0]
      sigma_BN: [0.0, 0.0, -0.41421356] # body x (disk normal) on the Sun: -90 deg about N z
      omega_BN_B_rad_s: [0.0, 0.0, 0.0]
    cost:
      - type: control_effort
        weights: [10.0, 10.0, 10.0, 100.0, 100.0, 100.0]

  - name: target
    model: spacecraft
    mass_kg: 100.0
    inertia_kg_m2: [[10.0, 0.0, 0.0], [0.0, 12.0, 0.0], [0.0, 0.0, 8.0]]
    thrust_max_N: 1.0
    torque_max_N_m: 0.1
    initial_state:
      r_DC_H_m: [0.0, 0.0, 0.0]
      v_DC_H_m_s: [0.0, 0.0, 0.0]
      sigma_BN: [0.0, 0.0, -0.41421356] # array normal (body x) on the Sun
      omega_BN_B_rad_s: [0.0, 0.0, 0.0]
    cost:
      - type: control_effort
        weights: [10.0, 10.0, 10.0, 100.0, 100.0, 100.0]
