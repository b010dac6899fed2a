#!/usr/bin/env bash
# tools/campaign end to end: a 12-run dispersed campaign on GNU parallel passes and is
# aggregated; any run flown again alone gives the same report (run i depends on the seed and i
# alone); the same campaign again gives the same campaign.json; a bad file is refused with its
# file, line and key.
set -euo pipefail
src="$1" work="$2"
rm -rf "$work" && mkdir -p "$work"
fail() { echo "FAILED: $*" >&2; exit 1; }
file="$src/tools/campaigns/short_dispersed.toml"
"$src/tools/campaign" run "$file" --out "$work/a" --jobs 2 || fail "the campaign did not pass"
python3 - "$work/a/campaign.json" <<'PY' || fail "campaign.json"
import json, sys
c = json.load(open(sys.argv[1]))
s = c["summary"]
assert s["runs"] == 12 and s["passed"] == 12, s
assert len(c["runs"]) == 12
assert s["max_box_deviation_m"]["max"] > 0
# Some runs drew the navigation jump, some did not (probability 0.25).
jumps = sum(1 for r in c["runs"] if "nav_jump" in r["params"])
assert 0 < jumps < 12, jumps
PY
# The plots of the distributions (matplotlib, installed by ./tools/setup).
[[ -s "$work/a/distributions.png" && -s "$work/a/deviation_vs_wind.png" ]] || fail "no plots"
# Run 5 alone, into another folder: the same report as inside the campaign.
"$src/tools/campaign" one "$file" 5 --out "$work/alone"
"$src/tools/compare-reports" "$work/a/run-00005" "$work/alone/run-00005" ||
  fail "run 5 alone differs from run 5 in the campaign"
# The whole campaign again (one job at a time): the same runs, the same figures.
"$src/tools/campaign" run "$file" --out "$work/b" --jobs 1 >/dev/null 2>&1 ||
  fail "the second campaign did not pass"
python3 - "$work/a/campaign.json" "$work/b/campaign.json" <<'PY' || fail "two campaigns differ"
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
for ra, rb in zip(a["runs"], b["runs"]):
    assert ra["params"] == rb["params"], (ra["index"], ra["params"], rb["params"])
    for key in ("max_box_deviation_m", "tube_violation_steps", "energy_kwh", "completed"):
        assert ra[key] == rb[key], (ra["index"], key, ra[key], rb[key])
PY
# Processor in the loop: a 2-run PIL campaign (the M7 image in QEMU, one per run, with message
# loss at the bridge) passes, each run on the image.
"$src/tools/campaign" run "$src/tools/campaigns/short_pil.toml" --out "$work/pil" --jobs 2 ||
  fail "the PIL campaign did not pass"
python3 - "$work/pil" <<'PY' || fail "the PIL campaign's runs"
import json, sys
c = json.load(open(f"{sys.argv[1]}/campaign.json"))
assert c["summary"]["kind"] == "pil" and c["summary"]["passed"] == 2, c["summary"]
for r in c["runs"]:
    fc = open(f"{sys.argv[1]}/run-{r['index']:05d}/fc.log").read()
    assert "firmware image" in fc, fc  # flown by the image, not airtube-fc
PY
# The world's items on every kind: a PIL campaign with unequal motors passes, each run flown by
# the image with the motors drawn; an in-process campaign with lost states and a motor stop
# runs every flight, and calls the motor stops crashes.
"$src/tools/campaign" run "$src/tools/campaigns/short_pil_motors.toml" --out "$work/pil-motors" \
  --jobs 2 || fail "the PIL campaign with unequal motors did not pass"
python3 - "$work/pil-motors" <<'PY' || fail "the PIL campaign with unequal motors"
import json, sys
c = json.load(open(f"{sys.argv[1]}/campaign.json"))
assert c["summary"]["kind"] == "pil" and c["summary"]["passed"] == 2, c["summary"]
for r in c["runs"]:
    assert len(r["params"]["motor_scale"]) == 4 and len(set(r["params"]["motor_scale"])) == 4, r
    run = json.load(open(f"{sys.argv[1]}/run-{r['index']:05d}/run.json"))
    cmd = run["command"]
    assert "--motor-scale" in cmd and cmd[cmd.index("--kind") + 1] == "pil", cmd
PY
rc=0
"$src/tools/campaign" run "$src/tools/campaigns/short_motor_stop.toml" --out "$work/motor-stop" \
  --jobs 2 >"$work/motor-stop.log" 2>&1 || rc=$?
python3 - "$work/motor-stop" "$rc" <<'PY' || fail "the in-process campaign with a motor stop"
import json, sys
c = json.load(open(f"{sys.argv[1]}/campaign.json"))
runs = c["runs"]
assert c["summary"]["kind"] == "in-process" and len(runs) == 4, c["summary"]
stopped = [r for r in runs if "motor_stop" in r["params"]]
assert 0 < len(stopped) < 4, [r["params"] for r in runs]
for r in runs:
    assert 0.01 <= r["params"]["drop_rate"] <= 0.05, r["params"]
    report = json.load(open(f"{sys.argv[1]}/run-{r['index']:05d}/report.json"))
    if "motor_stop" in r["params"]:
        assert report["crashed"], (r["index"], report["outcome"])
    else:
        assert report["completed"] and not report["crashed"], (r["index"], report["outcome"])
assert int(sys.argv[2]) == 1, "the campaign with crashes must not exit 0"
print(f"motor stops: {len(stopped)} of 4 runs, each a crash; lost states in all, the others landed")
PY
# One single failure a run over LCM with the hot standby (the first 10 runs of the 1,000-run
# file: two computers killed, a reset, link cuts, navigation jumps and a motor stop): every run
# but the motor stop completes with no crash, the motor stop crashes and is counted on its own,
# and so the campaign exits 0.
rc=0
"$src/tools/campaign" run "$src/tools/campaigns/short_single_failures.toml" --runs 10   --out "$work/single" --jobs 2 >"$work/single.log" 2>&1 || rc=$?
python3 - "$work/single" "$rc" <<'PY' || fail "the single-failure campaign: $(tail -3 "$work/single.log")"
import json, sys
c = json.load(open(f"{sys.argv[1]}/campaign.json"))
s = c["summary"]
kinds = {r["params"]["single_failure"]["kind"] for r in c["runs"]}
assert {"motor_stop", "computer_killed", "link_cut", "nav_jump"} <= kinds, kinds
for r in c["runs"]:
    f = r["params"]["single_failure"]
    report = json.load(open(f"{sys.argv[1]}/run-{r['index']:05d}/report.json"))
    if f["kind"] == "motor_stop":
        assert report["crashed"], (r["index"], report["outcome"])
        continue
    assert report["completed"] and not report["crashed"] and report["tube_violation_steps"] == 0, \
        (r["index"], f, report["outcome"])
    switches = report["command_selection"]["switches"]
    if f["kind"] in ("computer_killed", "link_cut"):
        assert [w["to"] for w in switches] == ["B"], (r["index"], f, switches)
        assert report["command_selection"]["steps_without_command"] == 0, (r["index"], f)
stops = s["single_failures"]["motor_stop"]
assert stops["crashed"] == stops["runs"] > 0, stops
assert s["counted_runs"] == 10 - stops["runs"] and s["counted_passed"] == s["counted_runs"], s
assert s["counted_crashed"] == 0, s
assert int(sys.argv[2]) == 0, "a campaign whose only failures are motor stops must pass"
print(f"single failures: {s['counted_passed']} of {s['counted_runs']} passed; "
      f"{stops['runs']} motor stop(s), each a crash, counted on their own")
PY
grep -q "| motor_stop | " "$work/single/summary.md" || fail "no motor-stop row in summary.md"
# The same on the emulated M7 board as A, airtube-fc as B: the board's emulator killed in one
# run, the board reset by the emulator in the other; both fly on with no step lost.
"$src/tools/campaign" run "$src/tools/campaigns/short_pil_single_failures.toml" --runs 2 \
  --out "$work/pil-single" --jobs 2 >"$work/pil-single.log" 2>&1 ||
  fail "the PIL single-failure campaign: $(tail -3 "$work/pil-single.log")"
python3 - "$work/pil-single" <<'PY' || fail "the PIL single-failure campaign's runs"
import json, sys
c = json.load(open(f"{sys.argv[1]}/campaign.json"))
kinds = sorted(r["params"]["single_failure"]["kind"] for r in c["runs"])
assert kinds == ["computer_killed", "computer_reset"], kinds
for r in c["runs"]:
    report = json.load(open(f"{sys.argv[1]}/run-{r['index']:05d}/report.json"))
    assert report["completed"] and not report["crashed"] and report["tube_violation_steps"] == 0, r
    assert report["command_selection"]["steps_without_command"] == 0, r
    assert [w["to"] for w in report["command_selection"]["switches"]] == ["B"], r
print("PIL single failures: the board killed, and reset; B flew on both times")
PY
for bad in 'kind = "in-process"\nstandby = true' \
           'kind = "lcm"\n[single_failure]\nkinds = ["computer_killed"]'; do
  printf 'name = "bad"\nroute = "tools/routes/short_test.toml"\n%b\n' "$bad" >"$work/bad-sf.toml"
  set +e
  msg=$("$src/tools/campaign" run "$work/bad-sf.toml" --out "$work/bad-sf" 2>&1)
  rc=$?
  set -e
  [[ $rc -eq 2 && ( "$msg" == *"kind lcm or pil only"* || "$msg" == *"needs standby = true"* ) ]] ||
    fail "a single-failure file that cannot fly: exit $rc: $msg"
done
# A bad campaign file: refused with file, line and key, exit 2.
cat >"$work/bad.toml" <<'TOML'
name = "bad"
route = "tools/routes/short_test.toml"
runs = 3

[dispersions]
wind_speed_mps = { dist = "uniform", min = 0, max = 99 }
TOML
set +e
msg=$("$src/tools/campaign" run "$work/bad.toml" --out "$work/bad" 2>&1)
rc=$?
set -e
[[ $rc -eq 2 ]] || fail "bad file: exit $rc, expected 2"
[[ "$msg" == *"bad.toml:6: key 'dispersions.wind_speed_mps': must be in [0.0, 40.0], got 99"* ]] ||
  fail "bad file message: $msg"
echo "campaign: ok"
