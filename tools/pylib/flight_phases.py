"""The phase of flight of every step of a run folder, from its trajectory.csv: what the reference
asked of the vehicle at that step (the plan's timed point, for the tracking controller), so that
the same route gives the same phases whatever the controller did; where a step has no timed
reference (the contouring controller decides its own progress: the columns are NaN), what the
vehicle did (its altitude and velocity).

  ground    on the ground at rest (the arming, a stop's dwell, after the landing)
  take-off  the reference climbs, more up than across (a sloped cruise is cruise)
  landing   the reference descends, more down than across
  turn      in horizontal flight, the reference's course turns faster than TURN_RATE_DEGPS
  hover     airborne, the reference at rest (a settle hover at the top of a climb)
  cruise    the rest of horizontal flight

usage: python3 flight_phases.py RUN_DIR   (prints the steps of each phase)
"""
import csv
import math
import os
import sys

PHASES = ("ground", "take-off", "cruise", "turn", "hover", "landing")
VERTICAL_MPS = 0.2  # reference vertical speed that makes a step a climb or a descent
MOVING_MPS = 0.5  # reference speed below which the reference is at rest
ON_GROUND_M = 0.5  # altitude below which a reference at rest is on the ground
TURN_RATE_DEGPS = 1.0  # course rate that makes a horizontal step a turn


class PhaseError(Exception):
    pass


def step_key(t_s):
    """The step of a time in seconds (10 steps a second): the key that joins the CSVs."""
    return int(round(t_s * 10))


def classify(trajectory_csv):
    """{step key: phase} for every row of a trajectory.csv."""
    try:
        with open(trajectory_csv) as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        raise PhaseError(f"{trajectory_csv}: cannot be read: {e.strerror}")
    needed = ("t_s", "ref_z_m", "ref_vx_mps", "ref_vy_mps", "ref_vz_mps", "z_m", "vx_mps",
              "vy_mps", "vz_mps")
    if rows and any(c not in rows[0] for c in needed):
        missing = [c for c in needed if c not in rows[0]]
        raise PhaseError(f"{trajectory_csv}: no column {', '.join(missing)}")
    phases = {}
    last_course = None
    last_t = None
    for line, row in enumerate(rows, start=2):
        try:
            t = float(row["t_s"])
            z = float(row["ref_z_m"])
            vx, vy, vz = (float(row[c]) for c in ("ref_vx_mps", "ref_vy_mps", "ref_vz_mps"))
            if any(math.isnan(v) for v in (z, vx, vy, vz)):
                z = float(row["z_m"])
                vx, vy, vz = (float(row[c]) for c in ("vx_mps", "vy_mps", "vz_mps"))
        except ValueError as e:
            raise PhaseError(f"{trajectory_csv}:{line}: {e}")
        horizontal = math.hypot(vx, vy)
        course = math.atan2(vy, vx) if horizontal > MOVING_MPS else None
        rate = 0.0
        if course is not None and last_course is not None and t > last_t:
            turn = math.atan2(math.sin(course - last_course), math.cos(course - last_course))
            rate = abs(math.degrees(turn)) / (t - last_t)
        vertical = abs(vz) > VERTICAL_MPS and abs(vz) > horizontal
        if vertical and vz > 0:
            phase = "take-off"
        elif vertical:
            phase = "landing"
        elif math.hypot(horizontal, vz) < MOVING_MPS:
            phase = "ground" if z < ON_GROUND_M else "hover"
        elif rate > TURN_RATE_DEGPS:
            phase = "turn"
        else:
            phase = "cruise"
        phases[step_key(t)] = phase
        last_course, last_t = course, t
    return phases


def main():
    if len(sys.argv) != 2 or sys.argv[1] in ("-h", "--help"):
        print(__doc__)
        return 0 if len(sys.argv) == 2 else 2
    try:
        phases = classify(os.path.join(sys.argv[1], "trajectory.csv"))
    except PhaseError as e:
        print(f"flight_phases: {e}", file=sys.stderr)
        return 1
    for p in PHASES:
        print(f"{p:9s} {sum(1 for v in phases.values() if v == p)} steps")
    return 0


if __name__ == "__main__":
    sys.exit(main())
