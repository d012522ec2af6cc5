#!/usr/bin/python3
"""Figures of a Monte Carlo campaign (scripts/montecarlo.sh manifests).

Usage: scripts/plot_montecarlo.py MANIFEST.csv... -o DIR [--format png|pdf]

Writes into DIR:
  violation_rates.<fmt>   per mode, the share of completed runs that violated
                          any constraint on the truth (/metrics/constraints),
                          with 95 % Wilson intervals;
  tube_utilisation.<fmt>  histogram of each WOLF run's worst tube utilisation
                          (/metrics/tube/worst_utilisation), when there are
                          WOLF runs.
Runs whose status is not "ok" or whose file is incomplete are left out (and
counted in the titles). A run is its mode and seed (the manifest's) and
its scenario and config (the file's attributes): one that several
manifests list (a campaign's runs copied into a larger one) is counted
once. Prints each mode's count of violating runs. Exits with status 2 and
a message naming the file and dataset when a completed run lacks one it
needs.
"""
import argparse
import csv
import math
import os
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def fail(message):
    print(f"plot_montecarlo.py: {message}", file=sys.stderr)
    sys.exit(2)


def wilson(k, n, z=1.959963984540054):
    if n == 0:
        return (0.0, 1.0)
    p = k / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    # The interval contains p; the clamp keeps rounding (centre - half ~ 1e-18
    # at k = 0) from putting an end on the wrong side of it.
    return (max(0.0, min(p, centre - half)), min(1.0, max(p, centre + half)))


def read_runs(manifests):
    runs, skipped, repeated, seen = [], 0, 0, set()
    for manifest in manifests:
        try:
            with open(manifest, newline="") as handle:
                rows = list(csv.DictReader(handle))
        except OSError as e:
            fail(f"cannot open {manifest}: {e}")
        if rows and "path" not in rows[0]:
            fail(f"{manifest}: not a WOLF manifest (no path column)")
        for row in rows:
            path = row["path"]
            if row["status"] != "ok" or not os.path.exists(path):
                skipped += 1
                continue
            with h5py.File(path, "r") as f:
                if f.attrs.get("complete", 0) != 1:
                    skipped += 1
                    continue
                mode = f.attrs["mode"]
                mode = mode.decode() if isinstance(mode, bytes) else str(mode)
                key = (row["mode"], row["seed"], str(f.attrs.get("scenario_yaml")),
                       str(f.attrs.get("config_yaml")))
                if key in seen:
                    repeated += 1
                    continue
                seen.add(key)
                if "metrics/constraints" not in f:
                    fail(f"{path}: missing dataset metrics/constraints")
                table = f["metrics/constraints"][()]
                violated = bool(table.size and table[:, 1].max() > 0)
                worst = None
                if mode == "wolf":
                    if "metrics/tube/worst_utilisation" not in f:
                        fail(f"{path}: missing dataset metrics/tube/worst_utilisation")
                    worst = float(np.max(f["metrics/tube/worst_utilisation"][()]))
                runs.append({"mode": mode, "violated": violated, "worst": worst})
    if repeated:
        print(f"plot_montecarlo.py: {repeated} runs listed again (same mode, seed, scenario and config)"
              " counted once")
    return runs, skipped


def plot_violations(runs, skipped, out):
    modes = sorted({r["mode"] for r in runs})
    rates, lows, highs, labels = [], [], [], []
    for m in modes:
        flags = [r["violated"] for r in runs if r["mode"] == m]
        k, n = sum(flags), len(flags)
        lo, hi = wilson(k, n)
        rates.append(k / n)
        lows.append(k / n - lo)
        highs.append(hi - k / n)
        labels.append(f"{m}\n{k}/{n}")
        print(f"plot_montecarlo.py: {m}: {k} of {n} runs violating a constraint")
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.bar(labels, [100 * r for r in rates], yerr=[[100 * v for v in lows], [100 * v for v in highs]],
           capsize=6, color="tab:red", alpha=0.8)
    ax.set_ylabel("runs violating a constraint [%]")
    ax.set_ylim(0, 100)
    ax.set_title(f"constraint violations on the truth (95 % Wilson intervals)"
                 + (f"; {skipped} runs left out" if skipped else ""))
    fig.tight_layout()
    fig.savefig(out)
    plt.close(fig)


def plot_utilisation(runs, out):
    worst = [r["worst"] for r in runs if r["mode"] == "wolf"]
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.hist(worst, bins=np.linspace(0, max(1.0, max(worst)), 21), color="tab:blue", alpha=0.8)
    ax.axvline(1.0, color="k", linestyle="--", label="tube boundary")
    ax.set_xlabel("worst tube utilisation of a run (max |s| / Phi)")
    ax.set_ylabel("WOLF runs")
    ax.legend()
    fig.tight_layout()
    fig.savefig(out)
    plt.close(fig)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("manifests", nargs="+")
    parser.add_argument("-o", "--output", required=True)
    parser.add_argument("--format", choices=["png", "pdf"], default="png")
    args = parser.parse_args()
    runs, skipped = read_runs(args.manifests)
    if not runs:
        fail("no completed runs in the manifests")
    os.makedirs(args.output, exist_ok=True)
    plot_violations(runs, skipped, os.path.join(args.output, f"violation_rates.{args.format}"))
    if any(r["mode"] == "wolf" for r in runs):
        plot_utilisation(runs, os.path.join(args.output, f"tube_utilisation.{args.format}"))
    print(f"plot_montecarlo.py: figures written to {args.output}")


if __name__ == "__main__":
    main()
