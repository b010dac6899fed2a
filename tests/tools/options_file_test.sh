#!/usr/bin/env bash
# One options file for every flight kind (--options-file: each key an option's long name): the
# in-process flight from the file equals the one given the same options on its command line, the
# LCM flight from the same file equals the in-process one to the last bit, the command line
# wins over the file, and a key that is no option is refused naming the file.
#   options_file_test.sh SOURCE_DIR BUILD_DIR WORK_DIR
set -euo pipefail
src=$1 bin=$2 work=$3
fail() { echo "FAILED: $*" >&2; exit 1; }
rm -rf "$work" && mkdir -p "$work"
cat >"$work/flight.toml" <<TOML
# the mission
route = "$src/tools/routes/short_test.toml"
tube-radius = 8
attitude-limit-deg = 25
# the world
esc-chain = true
wind-east = 5
gust-std = 1
plant-mass-scale = 1.1
motor-scale = [0.95, 1, 1.03, 0.97]
motor-lag-ms = 50
nav-jump-from = 60
nav-jump-s = 0.3
nav-jump-m = 40
TOML
fly="$bin/tools/airtube-fly"
"$fly" --options-file "$work/flight.toml" --out "$work/file" --no-plots --quiet >/dev/null
"$fly" --route "$src/tools/routes/short_test.toml" --tube-radius 8 --attitude-limit-deg 25 \
  --esc-chain --wind-east 5 --gust-std 1 --plant-mass-scale 1.1 --motor-scale 0.95,1,1.03,0.97 \
  --motor-lag-ms 50 --nav-jump-from 60 --nav-jump-s 0.3 --nav-jump-m 40 --out "$work/typed" \
  --no-plots --quiet >/dev/null
"$src/tools/compare-runs" "$work/file" "$work/typed" --tol 0 || fail "the file's flight differs"
"$src/tools/lcm-flight" --bin-dir "$bin" --options-file "$work/flight.toml" --insecure \
  --out "$work/lcm" --no-plots --quiet >"$work/lcm.log" 2>&1 ||
  fail "the LCM flight from the file: $(tail -5 "$work/lcm.log")"
"$src/tools/compare-runs" "$work/file" "$work/lcm" --tol 0 ||
  fail "the LCM flight from the same file differs from the in-process one"
# Both reports state the one world: the in-process from its options, the LCM one from the
# record (each process's part).
python3 - "$work/file/report.json" "$work/lcm/report.json" <<'PY' || fail "the reports' worlds differ"
import json, sys
a, b = (json.load(open(p))["world"] for p in sys.argv[1:3])
assert a == b, (a, b)
assert a["vehicle_as_built"]["mass_scale"] == 1.1 and a["nav_jump"]["m"] == 40, a
PY
"$fly" --options-file "$work/flight.toml" --tube-radius 9 --out "$work/override" --no-plots \
  --quiet >/dev/null
python3 -c "import json,sys; r=json.load(open('$work/override/report.json')); sys.exit(r['tube_radius_m'] != 9)" ||
  fail "the command line did not win over the file"
printf 'tube-radiu = 3\n' >"$work/typo.toml"
rc=0; out=$("$fly" --options-file "$work/typo.toml" --no-plots 2>&1) || rc=$?
[[ $rc != 0 && $out == *"typo.toml: "*"tube-radiu"* ]] || fail "airtube-fly took a typo (exit $rc): $out"
rc=0; out=$("$src/tools/lcm-flight" --bin-dir "$bin" --options-file "$work/typo.toml" 2>&1) || rc=$?
[[ $rc == 2 && $out == *"--tube-radiu"* ]] || fail "lcm-flight took a typo (exit $rc): $out"
printf '[mission]\ntube-radius = 3\n' >"$work/table.toml"
rc=0; out=$("$src/tools/lcm-flight" --bin-dir "$bin" --options-file "$work/table.toml" 2>&1) || rc=$?
[[ $rc == 2 && $out == *"table.toml: key 'mission': a table"* ]] || fail "a table was taken: $out"
echo "options_file_test: one file, in process and over LCM, equal to the last bit"
