#!/usr/bin/python3
"""Figures of one WOLF run (the paper's figure layout).

Usage: scripts/plot_run.py RUN.h5 -o DIR [--format png|pdf]

Writes into DIR:
  trajectories.<fmt>  positions in the Hill frame (circle: start, square: end)
                      and each agent's body-x pointing direction;
  thrust.<fmt>        thrust magnitude normalised by each agent's bound;
  jamming.<fmt>       SINR with the 5 dB line, detection probability overlaid
                      (jamming runs);
  sun_blocking.<fmt>  occlusion fractions and battery percentage, with the
                      panel-gain background shading (sun-blocking runs);
  tube.<fmt>          per agent, the tube utilisation of the truth (1: on the
                      tube's boundary) and the flown nominal's boundary-layer
                      widths Phi (wolf runs).
Exits with status 2 and a message naming the missing dataset when the file
lacks one it needs.
"""
import argparse
import os
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import yaml  # noqa: E402  (python3-yaml ships with matplotlib's dependencies)


def fail(message):
    print(f"plot_run.py: {message}", file=sys.stderr)
    sys.exit(2)


def need(f, path):
    if path not in f:
        fail(f"{f.filename}: missing dataset {path}")
    return f[path][()]


def dcm_bn(sigma):
    """[BN] from MRPs (Schaub & Junkins)."""
    s2 = float(sigma @ sigma)
    S = np.array([[0, -sigma[2], sigma[1]], [sigma[2], 0, -sigma[0]], [-sigma[1], sigma[0], 0]])
    return np.eye(3) + (8 * S @ S - 4 * (1 - s2) * S) / (1 + s2) ** 2


def thrust_bounds(f):
    scenario = yaml.safe_load(f.attrs["scenario_yaml"])
    return {a["name"]: a.get("thrust_max_N") for a in scenario.get("agents", [])}


def plot_trajectories(f, agents, out):
    fig = plt.figure(figsize=(11, 5))
    ax = fig.add_subplot(1, 2, 1, projection="3d")
    bx = fig.add_subplot(1, 2, 2, projection="3d")
    for name in agents:
        x = need(f, f"agents/{name}/truth/x")
        r = x[:, :3]
        (line,) = ax.plot(r[:, 0], r[:, 1], r[:, 2], label=name)
        ax.scatter(*r[0], marker="o", color=line.get_color())
        ax.scatter(*r[-1], marker="s", color=line.get_color())
        if x.shape[1] >= 12:  # spacecraft: body x axis in N
            b = np.array([dcm_bn(s).T @ np.array([1.0, 0.0, 0.0]) for s in x[:, 6:9]])
            bx.plot(b[:, 0], b[:, 1], b[:, 2], color=line.get_color(), label=name)
            bx.scatter(*b[0], marker="o", color=line.get_color())
            bx.scatter(*b[-1], marker="s", color=line.get_color())
    ax.set_xlabel("x radial [m]")
    ax.set_ylabel("y along-track [m]")
    ax.set_zlabel("z normal [m]")
    ax.set_title("position in the Hill frame")
    ax.legend()
    bx.set_title("body x axis (inertial)")
    fig.tight_layout()
    fig.savefig(out)
    plt.close(fig)


def plot_thrust(f, agents, out):
    bounds = thrust_bounds(f)
    fig, ax = plt.subplots(figsize=(8, 3.5))
    for name in agents:
        t = need(f, f"agents/{name}/truth/t_s")
        u = need(f, f"agents/{name}/truth/u")
        bound = bounds.get(name)
        if bound is None or u.shape[1] < 3:
            continue
        ax.plot(t, np.linalg.norm(u[:, :3], axis=1) / bound, label=name)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("|thrust| / thrust_max")
    ax.set_ylim(0, 1.05)
    ax.legend()
    fig.tight_layout()
    fig.savefig(out)
    plt.close(fig)


def plot_jamming(f, out):
    t = need(f, "metrics/jamming/t_s")
    sinr = need(f, "metrics/jamming/sinr_dB")
    p_det = need(f, "metrics/jamming/p_det")
    fig, ax = plt.subplots(figsize=(8, 3.5))
    ax.plot(t, sinr, label="SINR")
    ax.axhline(5.0, color="k", linestyle="--", label="5 dB")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("SINR [dB]")
    ax2 = ax.twinx()
    ax2.plot(t, p_det, color="tab:red", label="P_det")
    ax2.axhline(f["metrics/jamming"].attrs["p_bar"], color="tab:red", linestyle=":")
    ax2.set_ylabel("detection probability")
    ax.legend(loc="upper left")
    ax2.legend(loc="upper right")
    fig.tight_layout()
    fig.savefig(out)
    plt.close(fig)


def plot_sun_blocking(f, out):
    g = "metrics/sun_blocking/"
    t = need(f, g + "t_s")
    kp, km = need(f, g + "kappa_plus"), need(f, g + "kappa_minus")
    gain = need(f, g + "panel_gain")
    soc = need(f, g + "state_of_charge")
    fig, ax = plt.subplots(figsize=(8, 3.5))
    # Background: panel gain (sun-pointing factor), red where it falls.
    ax.pcolormesh(t, [0, 1.05], (1 - gain)[None, :-1], cmap="Reds",
                  vmin=0, vmax=1, shading="flat", alpha=0.4)
    ax.plot(t, kp, label="kappa_plus")
    ax.plot(t, km, label="kappa_minus")
    ax.set_ylim(0, 1.05)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("occlusion fraction")
    ax2 = ax.twinx()
    ax2.plot(t, 100 * soc, color="k", label="battery")
    ax2.set_ylabel("battery [%]")
    safe = f["metrics/sun_blocking"].attrs["safe_mode_time_s"]
    if np.isfinite(safe):
        ax2.axvline(safe, color="k", linestyle="--", label="safe mode")
    ax.legend(loc="upper left")
    ax2.legend(loc="upper right")
    fig.tight_layout()
    fig.savefig(out)
    plt.close(fig)


def columns(f, path):
    return [c.decode() if isinstance(c, bytes) else c for c in f[path].attrs["columns"]]


def plot_tube(f, agents, out):
    utilisation = need(f, "metrics/tube/utilisation")
    owners = columns(f, "metrics/tube/utilisation")
    fig, axes = plt.subplots(len(agents), 2, figsize=(11, 3.2 * len(agents)), squeeze=False)
    for row, name in enumerate(agents):
        base = f"agents/{name}/"
        t_truth = need(f, base + "truth/t_s")
        t = need(f, base + "nominal/t_s")
        tube = need(f, base + "tube/x")
        ax, bx = axes[row]
        ax.plot(t_truth, utilisation[:, owners.index(name)], label="max_j |s_j| / Phi_j")
        ax.axhline(1.0, color="k", linestyle="--", label="tube boundary")
        ax.set_ylim(0, 1.1)
        ax.set_title(f"{name}: the truth inside its tube")
        ax.set_xlabel("t [s]")
        ax.set_ylabel("utilisation")
        ax.legend(fontsize=7)
        for j, c in enumerate(columns(f, base + "tube/x")):
            if c.startswith("phi_"):
                bx.plot(t, tube[:, j], marker=".", label=c)
        bx.set_title(f"{name}: boundary-layer widths Phi at the flown knots")
        bx.set_xlabel("t [s]")
        bx.set_yscale("log")
        bx.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out)
    plt.close(fig)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("run")
    parser.add_argument("-o", "--output", required=True)
    parser.add_argument("--format", choices=["png", "pdf"], default="png")
    args = parser.parse_args()
    try:
        f = h5py.File(args.run, "r")
    except OSError as e:
        fail(f"cannot open {args.run}: {e}")
    with f:
        if f.attrs.get("complete", 0) != 1:
            fail(f"{args.run} is not a complete WOLF result")
        if "agents" not in f or not list(f["agents"].keys()):
            fail(f"{args.run}: missing group agents")
        agents = list(f["agents"].keys())
        os.makedirs(args.output, exist_ok=True)
        ext = args.format
        plot_trajectories(f, agents, os.path.join(args.output, f"trajectories.{ext}"))
        plot_thrust(f, agents, os.path.join(args.output, f"thrust.{ext}"))
        if "metrics/jamming" in f:
            plot_jamming(f, os.path.join(args.output, f"jamming.{ext}"))
        if "metrics/sun_blocking" in f:
            plot_sun_blocking(f, os.path.join(args.output, f"sun_blocking.{ext}"))
        if all(f"agents/{a}/tube" in f for a in agents):
            plot_tube(f, agents, os.path.join(args.output, f"tube.{ext}"))
    print(f"plot_run.py: figures written to {args.output}")


if __name__ == "__main__":
    main()
