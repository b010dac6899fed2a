#!/usr/bin/python3
"""Plots of a flight's run folder (written by airtube-fly): the paper's Fig. 3 (map with tube and
stops), Fig. 4 (3-D path), Fig. 5 (close-up of the path in the tube at the largest deviation),
plus motor forces, attitude, deviation and the solve-time histogram against the 100 ms period.

usage: plot_flight.py RUN_DIR     (reads report.json, trajectory.csv, reference.csv; writes PNGs)
"""
import argparse
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def load_csv(path):
    if not os.path.exists(path):
        sys.exit(f"plot_flight: missing {path}")
    data = np.genfromtxt(path, delimiter=",", names=True)
    if data.size == 0:
        sys.exit(f"plot_flight: {path} has no rows")
    return np.atleast_1d(data)


def tube_edges(ref, half_m):
    """Left and right horizontal edges of the tube: the reference offset along its normal."""
    vx, vy = ref["vx_mps"], ref["vy_mps"]
    speed = np.hypot(vx, vy)
    moving = speed > 0.5
    nx = np.where(moving, -vy / np.maximum(speed, 1e-9), np.nan)
    ny = np.where(moving, vx / np.maximum(speed, 1e-9), np.nan)
    left = (ref["x_m"] + half_m * nx, ref["y_m"] + half_m * ny)
    right = (ref["x_m"] - half_m * nx, ref["y_m"] - half_m * ny)
    return left, right


def fig_map(run, traj, ref, report, half):
    fig, ax = plt.subplots(figsize=(7, 8))
    (lx, ly), (rx, ry) = tube_edges(ref, half)
    ax.plot(lx / 1000, ly / 1000, color="tab:green", lw=0.6, label=f"tube (box ±{half:.0f} m)")
    ax.plot(rx / 1000, ry / 1000, color="tab:green", lw=0.6)
    ax.plot(ref["x_m"] / 1000, ref["y_m"] / 1000, "k--", lw=0.8, label="reference")
    ax.plot(traj["x_m"] / 1000, traj["y_m"] / 1000, color="tab:blue", lw=1.2, label="flown")
    for s in report["stops"]:
        ax.plot(s["x_m"] / 1000, s["y_m"] / 1000, "rv", ms=8)
        ax.annotate(s["name"], (s["x_m"] / 1000, s["y_m"] / 1000), textcoords="offset points",
                    xytext=(6, 4), fontsize=8)
    ax.set_xlabel("x east (km)")
    ax.set_ylabel("y north (km)")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_title(f"{report['route']}: route, tube and stops ({report['plant']} plant, "
                 f"{report['profile']} profile)")
    ax.legend(loc="best", fontsize=8)
    ax.grid(True, lw=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(run, "fig3_map.png"), dpi=120)
    plt.close(fig)


def fig_3d(run, traj, ref, report):
    fig = plt.figure(figsize=(8, 6))
    ax = fig.add_subplot(projection="3d")
    ax.plot(ref["x_m"] / 1000, ref["y_m"] / 1000, ref["z_m"], "k--", lw=0.8, label="reference")
    ax.plot(traj["x_m"] / 1000, traj["y_m"] / 1000, traj["z_m"], color="tab:blue", lw=1.2,
            label="flown")
    for s in report["stops"]:
        ax.scatter([s["x_m"] / 1000], [s["y_m"] / 1000], [0], color="red", marker="v")
    ax.set_xlabel("x east (km)")
    ax.set_ylabel("y north (km)")
    ax.set_zlabel("height (m)")
    ax.set_title("3-D path")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(run, "fig4_path3d.png"), dpi=120)
    plt.close(fig)


def fig_closeup(run, traj, report, half):
    dev = np.max(np.abs(np.vstack([traj["x_m"] - traj["ref_x_m"], traj["y_m"] - traj["ref_y_m"],
                                   traj["z_m"] - traj["ref_z_m"]])), axis=0)
    i = int(np.argmax(dev))
    t0 = traj["t_s"][i]
    sel = np.abs(traj["t_s"] - t0) <= 30
    t = traj["t_s"][sel]
    fig, axes = plt.subplots(3, 1, figsize=(8, 8), sharex=True)
    for ax, key, name in zip(axes, ["x_m", "y_m", "z_m"], ["x east", "y north", "height"]):
        r = traj["ref_" + key][sel]
        ax.fill_between(t, r - half, r + half, color="tab:green", alpha=0.15, label="tube box")
        ax.plot(t, r, "k--", lw=0.8, label="reference")
        ax.plot(t, traj[key][sel], color="tab:blue", lw=1.2, label="flown")
        ax.set_ylabel(f"{name} (m)")
        ax.grid(True, lw=0.3)
    axes[0].set_title(f"close-up at the largest deviation ({dev[i]:.2f} m at t = {t0:.1f} s)")
    axes[0].legend(fontsize=8, loc="best")
    axes[-1].set_xlabel("time (s)")
    fig.tight_layout()
    fig.savefig(os.path.join(run, "fig5_closeup.png"), dpi=120)
    plt.close(fig)
    return dev


def fig_forces(run, traj):
    fig, ax = plt.subplots(figsize=(9, 4))
    for m in range(1, 5):
        ax.plot(traj["t_s"], traj[f"u{m}_n"], lw=0.7, label=f"motor {m}")
    ax.axhline(0, color="gray", lw=0.5)
    ax.axhline(9000, color="red", lw=0.8, ls=":", label="9000 N limit")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("motor force (N)")
    ax.set_title("motor forces")
    ax.legend(fontsize=8, ncol=5)
    ax.grid(True, lw=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(run, "motor_forces.png"), dpi=120)
    plt.close(fig)


def fig_attitude(run, traj, report):
    fig, ax = plt.subplots(figsize=(9, 4))
    ax.plot(traj["t_s"], np.degrees(traj["roll_rad"]), lw=0.7, label="roll")
    ax.plot(traj["t_s"], np.degrees(traj["pitch_rad"]), lw=0.7, label="pitch")
    lim = report.get("attitude_limit_deg", 0)
    if lim and lim > 0:
        ax.axhline(lim, color="red", ls=":", lw=0.8, label=f"±{lim:.0f} deg limit")
        ax.axhline(-lim, color="red", ls=":", lw=0.8)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("angle (deg)")
    ax.set_title("attitude")
    ax.legend(fontsize=8)
    ax.grid(True, lw=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(run, "attitude.png"), dpi=120)
    plt.close(fig)


def fig_deviation(run, traj, dev, half):
    fig, ax = plt.subplots(figsize=(9, 3.5))
    ax.plot(traj["t_s"], dev, lw=0.7, label="largest per-axis deviation")
    ax.axhline(half, color="red", ls=":", lw=0.8, label=f"box half-width {half:.1f} m")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("deviation (m)")
    ax.set_title("distance from the reference point (per axis)")
    ax.legend(fontsize=8)
    ax.grid(True, lw=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(run, "deviation.png"), dpi=120)
    plt.close(fig)


def fig_solve_times(run, traj):
    us = traj["solve_us"][traj["solve_us"] > 0]
    fig, ax = plt.subplots(figsize=(8, 3.5))
    if us.size:
        bins = np.logspace(np.log10(max(us.min(), 0.5)), np.log10(2e5), 60)
        ax.hist(us, bins=bins, color="tab:blue")
    ax.axvline(1e5, color="red", lw=1, label="100 ms control period")
    ax.set_xscale("log")
    ax.set_xlabel("solve time per step (us, QP build included)")
    ax.set_ylabel("steps")
    ax.set_title("solve times against the control period")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(run, "solve_times.png"), dpi=120)
    plt.close(fig)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("run_dir", help="run folder written by airtube-fly")
    args = parser.parse_args()
    run = args.run_dir
    report_path = os.path.join(run, "report.json")
    if not os.path.exists(report_path):
        sys.exit(f"plot_flight: missing {report_path}")
    with open(report_path) as f:
        report = json.load(f)
    traj = load_csv(os.path.join(run, "trajectory.csv"))
    ref = load_csv(os.path.join(run, "reference.csv"))
    half = float(report["box_half_width_m"])
    fig_map(run, traj, ref, report, half)
    fig_3d(run, traj, ref, report)
    dev = fig_closeup(run, traj, report, half)
    fig_forces(run, traj)
    fig_attitude(run, traj, report)
    fig_deviation(run, traj, dev, half)
    fig_solve_times(run, traj)
    print(f"plot_flight: wrote 7 PNG files to {run}")


if __name__ == "__main__":
    main()
