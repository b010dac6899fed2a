#!/usr/bin/python3
"""Plots the Fig. 2 check written by airtube-model-compare: trajectory.csv and sweep.csv."""
import argparse
import csv
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_csv(path):
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        sys.exit(f"plot_model_comparison: cannot read {path}: {e}")
    if not rows:
        sys.exit(f"plot_model_comparison: {path} has no rows")
    return {key: [float(r[key]) for r in rows] for key in rows[0]}


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("folder", help="output folder of airtube-model-compare")
    args = parser.parse_args()
    folder = pathlib.Path(args.folder)
    traj = read_csv(folder / "trajectory.csv")
    sweep = read_csv(folder / "sweep.csv")

    fig, axes = plt.subplots(2, 2, figsize=(11, 8))
    t = traj["time_s"]
    for key, label in (("x_m", "x"), ("z_m", "z")):
        axes[0, 0].plot(t, traj["lin_" + key], label=f"linear {label}")
        axes[0, 0].plot(t, traj["nl_" + key], "--", label=f"nonlinear {label}")
    axes[0, 0].set(xlabel="time (s)", ylabel="position (m)", title="Same inputs, both models")
    axes[0, 0].legend()
    axes[0, 1].plot(t, traj["nl_pitch_deg"], label="pitch")
    axes[0, 1].plot(t, traj["nl_roll_deg"], label="roll")
    axes[0, 1].axhline(30, color="grey", ls=":")
    axes[0, 1].set(xlabel="time (s)", ylabel="angle (deg)", title="Attitude (nonlinear)")
    axes[0, 1].legend()
    axes[1, 0].plot(t, traj["horizontal_error_m"], label="horizontal")
    axes[1, 0].plot(t, traj["vertical_error_m"], label="vertical")
    axes[1, 0].set(xlabel="time (s)", ylabel="error (m)", title="Linear minus nonlinear")
    axes[1, 0].legend()
    peak = sweep["peak_pitch_deg"]
    axes[1, 1].plot(peak, [100 * e for e in sweep["relative_horizontal_error"]], "o-",
                    label="horizontal error / distance (%)")
    axes[1, 1].axvline(30, color="grey", ls=":")
    axes[1, 1].set(xlabel="peak pitch (deg)", ylabel="%", title="Error against peak tilt")
    axes[1, 1].legend()
    fig.tight_layout()
    out = folder / "model_comparison.png"
    fig.savefig(out, dpi=110)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
