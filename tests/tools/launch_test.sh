#!/usr/bin/env bash
# The one launcher (tools/launch): every kind from the same options, and what does not fit a
# kind refused before anything starts, with the reason. (Its flights are the LCM and PIL
# tests', the campaigns' and the fleets'; tools:options_file flies one file in process and over
# LCM to the same bit.)
#   launch_test.sh SOURCE_DIR BUILD_DIR WORK_DIR
set -euo pipefail
src=$1 bin=$2 work=$3
fail() { echo "FAILED: $*" >&2; exit 1; }
rm -rf "$work" && mkdir -p "$work"
launch="$src/tools/launch"
refused() {  # EXPECTED ARG...: exit 2 and the message
  local expected=$1 rc=0 out
  shift
  out=$("$launch" --bin-dir "$bin" "$@" 2>&1) || rc=$?
  [[ $rc == 2 && $out == *"$expected"* ]] || fail "'$*': exit $rc, wanted 2 with '$expected': $out"
}
refused "--realtime is for the distributed flights" --kind in-process --realtime
refused "--lcm-url is for the distributed flights" --kind in-process --lcm-url memq://
refused "--prefix is for the distributed flights" --kind in-process --prefix X_
refused "--kind wants in-process, lcm, pil or serial, got 'boat'" --kind boat
refused "--kind lcm with --pil" --kind lcm --pil
refused "--serial-device needs --key-file" --serial-device /dev/null
refused "--time-energy-weight and --jerk-limit are airtube-fc's" --pil --time-energy-weight 0.5
refused "--board wants mps2-an500 or netduinoplus2" --board cray --insecure
refused "route file 'nowhere.toml' not found" --route nowhere.toml --insecure
refused "unknown option '--wings'" --wings 4 --insecure
refused "--stale-from on the LCM flight" --stale-from 3 --stale-gap 1 --insecure \
  --route "$src/tools/routes/short_test.toml" --out "$work/gap"
[[ ! -e "$work/gap/flight.lcmlog" ]] || fail "the refused flight started"
refused "--tube-radius needs a value" --tube-radius
# The in-process kind: airtube-fly's own options go through to it.
"$launch" --bin-dir "$bin" --kind in-process --route "$src/tools/routes/short_test.toml" \
  --plant linear --float --out "$work/linear" --no-plots --quiet >/dev/null
python3 -c "import json,sys; r=json.load(open('$work/linear/report.json')); sys.exit(r['plant'] != 'linear')" ||
  fail "the in-process flight did not get --plant linear"
echo "launch_test: every refusal said why; the in-process kind took airtube-fly's options"
