"""What the games' independent metrics checks share: the chief's Hill frame
from its position and velocity, the report of each metric's difference
from its recomputation, and the command line (RUN.h5 SCENARIO.yaml, exit
status 1 on a mismatch)."""
import argparse
import sys

import h5py
import numpy as np
import yaml


def hill_dcm(r, v):
    """Rows o_r, o_t, o_h of the chief's Hill frame in N."""
    o_r = r / np.linalg.norm(r)
    h = np.cross(r, v)
    o_h = h / np.linalg.norm(h)
    return np.vstack([o_r, np.cross(o_h, o_r), o_h])


def compare(written, mine, checks):
    """Prints each metric's largest difference from its recomputation, relative
    to `scale` (the recomputation's largest magnitude when None), and returns
    how many exceed their tolerance. checks: (name, tolerance, scale)."""
    failures = 0
    for name, tol, scale in checks:
        values = written[name][()].ravel()
        scale = scale or max(np.abs(mine[name]).max(), 1e-300)
        err = np.abs(values - mine[name]).max() / scale
        ok = err <= tol
        failures += not ok
        print('%-32s max relative difference %.2e (tolerance %.0e) %s' %
              (name, err, tol, 'ok' if ok else 'MISMATCH'))
    return failures


def run_check(doc, check):
    """The command line shared by the games' checks: RUN.h5 SCENARIO.yaml;
    exits 1 when check(file, scenario) counts a failure."""
    ap = argparse.ArgumentParser(description=doc.split('\n\n')[0])
    ap.add_argument('run')
    ap.add_argument('scenario')
    args = ap.parse_args()
    with open(args.scenario) as s:
        scenario = yaml.safe_load(s)
    with h5py.File(args.run, 'r') as f:
        failures = check(f, scenario)
    sys.exit(1 if failures else 0)
