#!/usr/bin/env python3
"""Independent check of a jamming run's metrics against its truth states.

From the file's truth states and chief orbit and the scenario's parameters,
recomputes with the paper's equations, implemented here on their own (the
MRP direction cosine matrix formed explicitly, the WGS84 station rotated
with the Earth, unit lines of sight): the range, the pointing cosines c_Tg,
c_JT, c_TJ, the SINR, the ground-pointing departure and the detection
intensity integrated over the samples; compares them with /metrics/jamming.

  /usr/bin/python3 scripts/check_jamming_metrics.py RUN.h5 SCENARIO.yaml

The run must use the scenario's game parameters as written (no --set of the
game section but its p_bar, which the file records). Tolerances: 1e-9
relative for the pointwise metrics (the same equations in another order),
1e-3 relative for the intensity (sums over the samples against the
truth's CVODE integral: the thruster term held over each sample interval,
the RF term by the trapezoid rule; 3e-5 to 4e-4 on the shipped runs). Exit status 1 on a mismatch.
"""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from metrics_check import compare, hill_dcm, run_check  # noqa: E402
from plot_run import dcm_bn  # noqa: E402  (the MRP direction cosine matrix [BN])

EARTH_RATE_RAD_S = 7.2921150e-5
WGS84_A_M, WGS84_F = 6378137.0, 1.0 / 298.257223563


def station_n(t, st):
    lat, lon = np.radians(st['latitude_deg']), np.radians(st['longitude_deg'])
    alt = st['altitude_m']
    e2 = WGS84_F * (2.0 - WGS84_F)
    N = WGS84_A_M / np.sqrt(1.0 - e2 * np.sin(lat) ** 2)
    ecef = np.array([(N + alt) * np.cos(lat) * np.cos(lon), (N + alt) * np.cos(lat) * np.sin(lon),
                     (N * (1.0 - e2) + alt) * np.sin(lat)])
    th = np.radians(st['gmst_at_epoch_deg']) + EARTH_RATE_RAD_S * t
    c, s = np.cos(th), np.sin(th)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]) @ ecef


def gain(c, g_min, beamwidth_deg):
    beta = np.log((1.0 - g_min) / (0.5 - g_min)) / (1.0 - np.cos(np.radians(beamwidth_deg) / 2.0))
    return g_min + (1.0 - g_min) * np.exp(-beta * (1.0 - c))


def recompute(f, scenario):
    game = scenario['game']['jamming']
    det = game['detection']
    agents = {a['name']: a for a in scenario['agents']}
    T, J = game['target'], game['jammer']
    t = f['agents/%s/truth/t_s' % T][()].ravel()
    xT, xJ = f['agents/%s/truth/x' % T][()], f['agents/%s/truth/x' % J][()]
    thrust_J = f['agents/%s/truth/u' % J][()][:, :3] + f['agents/%s/truth/d' % J][()][:, :3]
    chief_t = f['chief/t_s'][()].ravel()
    if not np.array_equal(chief_t, t):
        sys.exit('check_jamming_metrics: chief and truth samples differ')
    rC, vC = f['chief/r_CN_N_m'][()], f['chief/v_CN_N_m_s'][()]
    bT_B = np.asarray(game['target_boresight_B'], float)
    bJ_B = np.asarray(game['jammer_boresight_B'], float)
    bT_B, bJ_B = bT_B / np.linalg.norm(bT_B), bJ_B / np.linalg.norm(bJ_B)
    out = {k: np.empty(len(t)) for k in ['range_m', 'c_Tg', 'c_TJ', 'c_JT', 'sinr', 'rf', 'thr']}
    sigma_r = 10.0 ** (game['sigma_r_dB'] / 10.0)
    for k in range(len(t)):
        H = hill_dcm(rC[k], vC[k])
        r_T, r_J = xT[k, 0:3], xJ[k, 0:3]
        to_g = H @ (station_n(t[k], game['ground_station']) - rC[k]) - r_T
        d_TJ = r_J - r_T
        d = np.linalg.norm(d_TJ)
        b_T = H @ dcm_bn(xT[k, 6:9]).T @ bT_B
        b_J = H @ dcm_bn(xJ[k, 6:9]).T @ bJ_B
        c_Tg, c_TJ, c_JT = b_T @ to_g / np.linalg.norm(to_g), b_T @ d_TJ / d, -(b_J @ d_TJ) / d
        g_Tg = gain(c_Tg, game['g_min'], game['target_beamwidth_deg'])
        g_TJ = gain(c_TJ, game['g_min'], game['target_beamwidth_deg'])
        g_JT = gain(c_JT, game['g_min'], game['jammer_beamwidth_deg'])
        d_eps2 = d * d + game.get('d_eps_m', 1.0) ** 2
        out['range_m'][k], out['c_Tg'][k], out['c_TJ'][k], out['c_JT'][k] = d, c_Tg, c_TJ, c_JT
        out['sinr'][k] = sigma_r * g_Tg / (1.0 + sigma_r * game['d_eq_m'] ** 2 / d_eps2 * g_JT * g_TJ)
        out['rf'][k] = det['rf_rate_at_ref_per_s'] * det['ref_range_m'] ** 2 * g_JT / d_eps2
        a = np.linalg.norm(thrust_J[k]) / agents[J]['mass_kg']
        eps = det['eps_accel_m_s2']
        out['thr'][k] = det['thruster_rate_per_m_s2_s'] * (np.sqrt(a * a + eps * eps) - eps)
    dt = np.diff(t)
    # The thrust is held over each sample interval (left point); the RF term
    # varies smoothly (trapezoid).
    lam = np.concatenate([[0.0], np.cumsum(0.5 * (out['rf'][1:] + out['rf'][:-1]) * dt +
                                           out['thr'][:-1] * dt)])
    out['lambda_detection'] = lam
    out['ground_pointing_departure_deg'] = np.degrees(np.arccos(np.clip(out['c_Tg'], -1.0, 1.0)))
    return out


def check(f, scenario):
    checks = [(name, 1e-9, None) for name in ['range_m', 'c_Tg', 'c_TJ', 'c_JT', 'sinr']]
    checks += [('ground_pointing_departure_deg', 1e-6, None), ('lambda_detection', 1e-3, None)]
    return compare(f['metrics/jamming'], recompute(f, scenario), checks)


if __name__ == '__main__':
    run_check(__doc__, check)
