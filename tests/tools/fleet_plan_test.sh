#!/usr/bin/env bash
# tools/fleet plan: the shipped fleet is planned with the delays its shared pads need and every
# pair of reference paths clear; an unsolvable fleet is an error naming the vehicles, the place
# and the time; a bad file names its line and key.
set -euo pipefail
src="$1" work="$2"
rm -rf "$work" && mkdir -p "$work"
fail() { echo "FAILED: $*" >&2; exit 1; }
fleet="$src/tools/fleets/bay_crossing.toml"
"$src/tools/fleet" plan "$fleet" --out "$work/ok" >"$work/ok.out" || fail "the shipped fleet: $(cat "$work/ok.out")"
python3 - "$work/ok/plan.json" <<'PY' || fail "plan.json"
import json, sys
p = json.load(open(sys.argv[1]))
v = {x["id"]: x for x in p["vehicles"]}
assert len(v) == 10
# V9 asks for V1's pad at V1's time, V10 for V5's: both must wait, nobody else.
assert v["V9"]["delay_s"] > 0 and v["V10"]["delay_s"] > 0, (v["V9"], v["V10"])
assert all(x["delay_s"] == 0 for k, x in v.items() if k not in ("V9", "V10")), v
# The opposite directions of one corridor are on different layers.
assert v["V1"]["layer_m"] != v["V2"]["layer_m"] and v["V3"]["layer_m"] != v["V4"]["layer_m"]
assert p["planned_min_gap"]["gap_m"] >= p["clear_m"], p["planned_min_gap"]
PY
# One layer and no delay allowed: V9 cannot leave with V1 from the same pad.
sed -e 's/^max_delay_s = .*/max_delay_s = 0/' -e 's/^layers_m = .*/layers_m = [100, 140]/' "$fleet" >"$work/tight.toml"
rc=0; msg=$(cd "$src" && ./tools/fleet plan "$work/tight.toml" --out "$work/tight" 2>&1) || rc=$?
[[ $rc -eq 2 ]] || fail "unsolvable plan: exit $rc"
[[ "$msg" == *"cannot place V9"*"it first meets V1 at fleet time 0.0 s"*"from the pad at Berkeley (UC campus)"*"40 m needed"* ]] ||
  fail "unsolvable plan message: $msg"
# A bad key.
sed -e 's/^separation_margin_m = .*/separation_margin_m = -5/' "$fleet" >"$work/bad.toml"
rc=0; msg=$("$src/tools/fleet" plan "$work/bad.toml" 2>&1) || rc=$?
[[ $rc -eq 2 && "$msg" == *"bad.toml:9: key 'separation_margin_m': must be in [0, 1000], got -5"* ]] ||
  fail "bad file: exit $rc, $msg"
echo "fleet plan: ok"
