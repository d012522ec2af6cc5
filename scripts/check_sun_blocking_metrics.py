#!/usr/bin/env python3
"""Independent check of a sun-blocking run's metrics against its truth states.

From the file's truth states and chief orbit and the scenario's parameters,
recomputes with the paper's equations, implemented here on their own (the
Hill frame from the chief's position and velocity, the MRP direction cosine
matrix formed explicitly, each solar ray's smoothed intersection with the
blocker's disk): each wing's occultation kappa_plus, kappa_minus (the area
average over the wing's midpoint quadrature, the scenario's reading), the
panel gain h(n_arr's), the generated and net power (the thrust power from
the target's applied thrust |u + d|), the shadowed flag (mean occultation
above 0.5) and the battery energy, integrated here from the recomputed net
power with the battery's clamp law (Heun's rule over the samples); compares
them with /metrics/sun_blocking.

  /usr/bin/python3 scripts/check_sun_blocking_metrics.py RUN.h5 SCENARIO.yaml

The solar-disk quadrature is the one the scenario's comment states: the
centre ray and 6 j rays on ring j at the ring's mid-radius, ring j's rays
rotated by half a step when j is odd, each weighted by its share of the
disk's area, on axes e1 = s x z_H / |s x z_H| (x_H when s is within 26 deg
of z_H), e2 = s x e1. The run must use the scenario's game parameters as
written. Tolerances: 1e-9 relative for the pointwise metrics (the same
equations in another order), 1e-3 of the capacity for the battery energy
(sums over the 1 s samples against the truth's CVODE integral). Exit
status 1 on a mismatch.
"""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from metrics_check import compare, hill_dcm, run_check  # noqa: E402
from plot_run import dcm_bn  # noqa: E402  (the MRP direction cosine matrix [BN])

SHADOWED_ABOVE = 0.5  # mean occultation of the two wings


def sigmoid(z):
    """1 / (1 + e^-z), in a form that does not overflow far from the disk."""
    return 0.5 * (1.0 + np.tanh(0.5 * z))


def solar_rays(s, angular_radius_rad, rings):
    """Rays s_m (unit, in the frame of s) and their weights."""
    helper = np.array([0.0, 0.0, 1.0]) if abs(s[2]) < 0.9 else np.array([1.0, 0.0, 0.0])
    e1 = np.cross(s, helper)
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(s, e1)
    width = 1.0 / (rings + 1)
    points, weights = [(0.0, 0.0)], [width * width]
    for j in range(1, rings + 1):
        inner, outer = j * width, (j + 1) * width
        count = 6 * j
        for i in range(count):
            phi = 2.0 * np.pi * (i + 0.5 * (j % 2)) / count
            mid = 0.5 * (inner + outer)
            points.append((mid * np.cos(phi), mid * np.sin(phi)))
            weights.append((outer * outer - inner * inner) / count)
    tr = np.tan(angular_radius_rad)
    rays = [s + tr * (a * e1 + b * e2) for a, b in points]
    return [r / np.linalg.norm(r) for r in rays], np.array(weights)


def occlusion(p, r_B, n_B, rays, weights, sb):
    """kappa(p): the paper's smoothed share of the solar rays the disk blocks."""
    kappa = 0.0
    for s_m, w_m in zip(rays, weights):
        ns = n_B @ s_m
        lam = (n_B @ (r_B - p)) * ns / (ns * ns + sb['eps_ray'] ** 2)
        x = p + lam * s_m
        kappa += w_m * sigmoid(lam / sb['delta_lambda_m']) * sigmoid(
            (sb['disk_radius_m'] ** 2 - np.sum((x - r_B) ** 2)) / sb['delta_R_m'] ** 2)
    return kappa


def wing_points(sb):
    ny, nz = sb['wing_points_y'], sb['wing_points_z']
    L, W = sb['wing_length_m'], sb['wing_width_m']
    return [(sb['wing_inner_m'] + (iy + 0.5) * L / ny, -0.5 * W + (iz + 0.5) * W / nz)
            for iy in range(ny) for iz in range(nz)]


def wing_occlusion(side, points, r_T, HB, r_B, n_B, rays, weights, sb):
    """kappa_plus (side 1) or kappa_minus (side -1): the mean over the wing's points."""
    return np.mean([occlusion(r_T + HB @ [0.0, side * y, z], r_B, n_B, rays, weights, sb)
                    for y, z in points])


def battery_rate(p_net, energy, capacity, width):
    """The battery's clamp law: charging fades near full, discharging near empty."""
    smooth = 1e-3  # W, the smoothing of the positive part

    def pos(x):
        return 0.5 * (x + np.sqrt(x * x + smooth * smooth))

    room = 1.0 - np.exp(-(capacity - energy) / width) if energy < capacity else 0.0
    available = 1.0 - np.exp(-energy / width) if energy > 0.0 else 0.0
    return pos(p_net) * room - pos(-p_net) * available


def recompute(f, scenario):
    sb = scenario['game']['sun_blocking']
    agents = {a['name']: a for a in scenario['agents']}
    B, T = sb['blocker'], sb['target']
    t = f['agents/%s/truth/t_s' % T][()].ravel()
    xB, xT = f['agents/%s/truth/x' % B][()], f['agents/%s/truth/x' % T][()]
    thrust_T = f['agents/%s/truth/u' % T][()][:, :3] + f['agents/%s/truth/d' % T][()][:, :3]
    if not np.array_equal(f['chief/t_s'][()].ravel(), t):
        sys.exit('check_sun_blocking_metrics: chief and truth samples differ')
    rC, vC = f['chief/r_CN_N_m'][()], f['chief/v_CN_N_m_s'][()]
    sun = sb['sun']
    ra, dec = np.radians(sun['right_ascension_deg']), np.radians(sun['declination_deg'])
    s_N = np.array([np.cos(dec) * np.cos(ra), np.cos(dec) * np.sin(ra), np.sin(dec)])
    n_disk_B = np.asarray(sb['disk_normal_B'], float)
    n_disk_B /= np.linalg.norm(n_disk_B)
    points = wing_points(sb)
    wing_area = sb['wing_length_m'] * sb['wing_width_m']
    names = ['kappa_plus', 'kappa_minus', 'panel_gain', 'p_gen_W', 'p_net_W']
    out = {k: np.empty(len(t)) for k in names}
    for k in range(len(t)):
        H = hill_dcm(rC[k], vC[k])
        s = H @ s_N
        rays, weights = solar_rays(s, np.radians(sun['angular_radius_deg']),
                                   sun['quadrature_rings'])
        r_B, r_T = xB[k, 0:3], xT[k, 0:3]
        n_B = H @ dcm_bn(xB[k, 6:9]).T @ n_disk_B
        HB = H @ dcm_bn(xT[k, 6:9]).T
        plus, minus = (wing_occlusion(side, points, r_T, HB, r_B, n_B, rays, weights, sb)
                       for side in (1.0, -1.0))
        c = (HB @ [1.0, 0.0, 0.0]) @ s
        gain = 0.5 * (c + np.sqrt(c * c + sb['eps_cos'] ** 2))
        p_gen = sb['efficiency'] * sun['irradiance_W_m2'] * gain * wing_area * (2.0 - plus - minus)
        p_thr = (sb['thrust_power_max_W'] * np.linalg.norm(thrust_T[k]) /
                 agents[T]['thrust_max_N'])
        out['kappa_plus'][k], out['kappa_minus'][k], out['panel_gain'][k] = plus, minus, gain
        out['p_gen_W'][k], out['p_net_W'][k] = p_gen, p_gen - sb['bus_power_W'] - p_thr
    out['shadowed'] = (0.5 * (out['kappa_plus'] + out['kappa_minus']) > SHADOWED_ABOVE).astype(float)
    battery = sb['battery']
    capacity, width = battery['capacity_J'], battery.get('clamp_width_J', 100.0)
    energy = np.empty(len(t))
    energy[0] = battery['initial_soc'] * capacity
    for k in range(len(t) - 1):
        h = t[k + 1] - t[k]
        r0 = battery_rate(out['p_net_W'][k], energy[k], capacity, width)
        r1 = battery_rate(out['p_net_W'][k + 1], energy[k] + h * r0, capacity, width)
        energy[k + 1] = energy[k] + 0.5 * h * (r0 + r1)
    out['battery_energy_J'] = energy
    return out, capacity


def check(f, scenario):
    if 'metrics/sun_blocking' not in f:
        sys.exit('check_sun_blocking_metrics: %s has no /metrics/sun_blocking' % f.filename)
    mine, capacity = recompute(f, scenario)
    pointwise = ['kappa_plus', 'kappa_minus', 'panel_gain', 'p_gen_W', 'p_net_W']
    checks = [(name, 1e-9, None) for name in pointwise]
    checks += [('shadowed', 0.0, 1.0), ('battery_energy_J', 1e-3, capacity)]
    return compare(f['metrics/sun_blocking'], mine, checks)


if __name__ == '__main__':
    run_check(__doc__, check)
