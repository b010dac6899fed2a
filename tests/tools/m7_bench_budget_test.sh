#!/usr/bin/env bash
# tools/m7-bench's phases and budget check on a made-up flight (no emulator): every step of a
# run folder gets its phase from the reference (ground, take-off, cruise, turn, hover, landing),
# each phase's worst step is compared with the budget, and a step planted over its phase's
# budget fails the check with the phase and the step's time; a budget that names no phase, or
# a limit that is not a positive number, is refused before anything is read.
# usage: m7_bench_budget_test.sh SOURCE_DIR WORK_DIR
set -euo pipefail
src=$1
work=$2
rm -rf "$work"
mkdir -p "$work"
fail() { echo "FAILED: $*" >&2; exit 1; }
image="$src/build-cortex-m7/firmware/airtube-fw-double.elf"
[[ -f "$image" ]] || fail "$image not built: run the cortex-m7 preset first (./tools/test does)"

# A flight of 100 steps: 10 on the ground, 20 climbing, 20 cruising east, 20 turning north (the
# first still on the cruise's course: 21 cruise steps, 19 turning),
# 10 hovering, 20 descending. Every step takes 1000 instructions, a take-off step 2000.
# With REFERENCE=nan the timed reference is missing, as in a contouring flight: the phases are
# the vehicle's own.
make_run() {  # DIR PLANT_T_S PLANT_INSTRUCTIONS [REFERENCE: given|nan]
  mkdir -p "$1"
  python3 - "$1" "$2" "$3" "${4:-given}" <<'PY'
import csv, math, sys
out, plant_t, plant_n, reference = sys.argv[1], float(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
traj = open(f"{out}/trajectory.csv", "w", newline="")
steps = open(f"{out}/fw_steps.csv", "w", newline="")
t = csv.writer(traj)
s = csv.writer(steps)
t.writerow(["t_s", "ref_z_m", "ref_vx_mps", "ref_vy_mps", "ref_vz_mps", "z_m", "vx_mps", "vy_mps",
            "vz_mps"])
s.writerow(["state_utime", "instructions", "sign_instructions", "step_with_signing_instructions",
            "stack_peak_bytes"])
for k in range(100):
    z, v = 50.0, (0.0, 0.0, 0.0)
    if k < 10:
        z = 0.0
    elif k < 30:
        v = (0.0, 0.0, 5.0)
    elif k < 50:
        v = (20.0, 0.0, 0.0)
    elif k < 70:
        a = math.radians(4.5 * (k - 50))  # 45 deg/s
        v = (20.0 * math.cos(a), 20.0 * math.sin(a), 0.0)
    elif k < 80:
        pass
    else:
        v = (0.0, 0.0, -5.0)
    n = 2000 if 10 <= k < 30 else 1000
    if abs(k * 0.1 - plant_t) < 1e-9:
        n = plant_n
    ref = [z, *v] if reference == "given" else ["nan"] * 4
    t.writerow([f"{k * 0.1:.1f}", *ref, z, *v])
    s.writerow([k * 100000, n, 100, n + 100, 4096])
open(f"{out}/report.json", "w").write('{"completed": true, "tube_violation_steps": 0}')
PY
}
cat >"$work/budget.json" <<'EOF'
{"max_instructions": {"mps2-an500-double": {"tracking": {
  "ground": 1500, "take-off": 2500, "cruise": 1500, "turn": 1500, "hover": 1500, "landing": 1500}}}}
EOF

refused() {  # RC RUN BUDGET TEXT: m7-bench on RUN with BUDGET exits RC and prints TEXT (a grep -E)
  local rc=0 out="$work/$(basename "$3" .json)-$(basename "$2").out"
  "$src/tools/m7-bench" --from-run "mps2-an500-double=$2" --budget "$3" >"$out" 2>&1 || rc=$?
  [[ $rc == "$1" ]] || fail "$3 on $2: exit $rc, not $1: $(cat "$out")"
  grep -Eq "$4" "$out" || fail "$3 on $2: not '$4': $(cat "$out")"
}

make_run "$work/within" -1 0
"$src/tools/m7-bench" --from-run "mps2-an500-double=$work/within" --budget "$work/budget.json" \
  >"$work/within.out" 2>&1 || fail "a flight within its budget failed: $(cat "$work/within.out")"
for phase in "ground 10" "take-off 20" "cruise 21" "turn 19" "hover 10" "landing 20"; do
  set -- $phase
  grep -Eq "^ +$1 +$2 " "$work/within.out" || fail "not $2 steps of $1: $(cat "$work/within.out")"
done
grep -q "memory RAM" "$work/within.out" || fail "no memory map: $(cat "$work/within.out")"
make_run "$work/own" -1 0 nan
"$src/tools/m7-bench" --from-run "mps2-an500-double=$work/own" >"$work/own.out" 2>&1 ||
  fail "a flight without a timed reference: $(cat "$work/own.out")"
[[ $(grep -E "^ +(ground|take-off|cruise|turn|hover|landing) " "$work/own.out" | awk '{print $1, $2}') == \
   $(grep -E "^ +(ground|take-off|cruise|turn|hover|landing) " "$work/within.out" | awk '{print $1, $2}') ]] ||
  fail "without a timed reference, other phases: $(cat "$work/own.out")"

# One turn step over the turn's budget (but under the take-off's): the check names both.
make_run "$work/over" 5.5 1600
refused 1 "$work/over" "$work/budget.json" \
  "over budget: mps2-an500-double tracking turn: the step at t = 5.5 s took 1600 instructions, over its budget of 1500"

# A memory region with less free than its budget (the M7 image's RAM region is 4 MiB).
python3 - "$work/budget.json" "$work/memory.json" <<'PY'
import json, sys
b = json.load(open(sys.argv[1]))
b["min_free_bytes"] = {"mps2-an500-double": {"RAM": 4 * 1024 * 1024}}
json.dump(b, open(sys.argv[2], "w"))
PY
refused 1 "$work/within" "$work/memory.json" \
  "over budget: mps2-an500-double memory RAM: [0-9]+ B free, under its budget of 4194304 B"

# Budgets that cannot be read are refused, with the key.
echo '{"max_instructions": {"mps2-an500-double": {"tracking": {"climb": 10}}}}' >"$work/bad1.json"
echo '{"max_instructions": {"mps2-an500-double": {"tracking": {"turn": -1}}}}' >"$work/bad2.json"
refused 2 "$work/within" "$work/bad1.json" "max_instructions.mps2-an500-double.tracking.climb: not a phase"
refused 2 "$work/within" "$work/bad2.json" \
  "max_instructions.mps2-an500-double.tracking.turn: -1 is not a positive number"
echo "m7-bench: phases and memory map read, the step over budget named, bad budgets refused"
