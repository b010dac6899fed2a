#!/usr/bin/env bash
# One port allocation (tools/pylib/lcm_ports.py, tools/lcm-lease): the programs' default URL is
# the allocator's first port; a held port is never leased twice and comes back when its holder
# dies, however it dies; and a campaign, a second campaign and a fleet flown at the same time
# on this machine all pass, every flight on a port of its own.
#   lcm_ports_test.sh SOURCE_DIR BUILD_DIR WORK_DIR
set -euo pipefail
src=$1 bin=$2 work=$3
fail() { echo "FAILED: $*" >&2; exit 1; }
rm -rf "$work" && mkdir -p "$work"
lease="$src/tools/lcm-lease"
# A lock folder of this test's own for the lease checks (the flights below use the machine's).
export AIRTUBE_LCM_LOCK_DIR="$work/locks"

first=$(python3 -c "import sys; sys.path.insert(0, '$src/tools/pylib'); import lcm_ports; print(lcm_ports.url(lcm_ports.FIRST_PORT))")
# (The help is read whole first: grep -q stopping early would break the pipe under pipefail.)
help=$("$bin/tools/nodes/airtube-sim" --help)
[[ $help == *"--lcm-url TEXT=$first"* ]] ||
  fail "airtube-sim's default URL is not the allocator's first ($first)"
prefix=$(python3 -c "import sys; sys.path.insert(0, '$src/tools/pylib'); import lcm_ports; print(lcm_ports.DEFAULT_PREFIX)")
[[ $help == *"--prefix TEXT=$prefix"* ]] ||
  fail "airtube-sim's default prefix is not the launcher's and keygen's ($prefix)"

# Held ports are not leased again; a block skips past them.
"$lease" --count 2 -- sleep 5 &
holder=$!
sleep 0.5
got=$("$lease" -- echo {url})
[[ $got == *":7669?"* ]] || fail "a third lease got $got (7667 and 7668 are held)"
got=$("$lease" --count 3 -- echo {ports})
[[ $got == "7669 7670 7671" ]] || fail "a block of three got '$got'"
kill -9 "$holder"  # the holder dies without a word: its ports come back
wait "$holder" 2>/dev/null || true
got=$("$lease" -- echo {url})
[[ $got == *":7667?"* ]] || fail "after the holder died the first port is still taken: $got"
out=$("$lease" --count 100000 -- true 2>&1) && fail "an impossible block was leased"
[[ $out == *"cannot lease 100000 ports"* ]] || fail "no reason given: $out"
out=$("$lease" -- echo {url2} 2>&1) && fail "{url2} without --count 2 ran"
[[ $out == *"needs --count 2"* ]] || fail "no reason given: $out"
unset AIRTUBE_LCM_LOCK_DIR

# Two campaigns of LCM flights and a fleet, all at once.
cat >"$work/lcm_pair.toml" <<TOML
name = "lcm_pair"
route = "tools/routes/short_test.toml"
kind = "lcm"
runs = 2
seed = 5
tube_radius_m = 10

[dispersions]
wind_speed_mps = { dist = "uniform", min = 0, max = 6 }
wind_toward_deg = { dist = "uniform", min = 0, max = 360 }
TOML
"$src/tools/campaign" run "$work/lcm_pair.toml" --out "$work/campaign-a" --jobs 2 \
  >"$work/campaign-a.log" 2>&1 &
a=$!
"$src/tools/campaign" run "$work/lcm_pair.toml" --out "$work/campaign-b" --jobs 2 \
  >"$work/campaign-b.log" 2>&1 &
b=$!
"$src/tools/fleet" run "$src/tools/fleets/bay_crossing.toml" --vehicles 2 --out "$work/fleet" \
  >"$work/fleet.log" 2>&1 || fail "the fleet failed: $(tail -20 "$work/fleet.log")"
wait "$a" || fail "campaign a failed: $(tail -20 "$work/campaign-a.log")"
wait "$b" || fail "campaign b failed: $(tail -20 "$work/campaign-b.log")"
python3 - "$work" <<'PY' || fail "the flights shared a port"
import glob, json, sys
work = sys.argv[1]
urls = [open(f).read().strip() for f in sorted(glob.glob(f"{work}/campaign-*/run-*/lcm-url.txt"))]
assert len(urls) == 4, urls
fleet = json.load(open(f"{work}/fleet/fleet.json"))
assert fleet["passed"], fleet["vehicles"]
urls += list(fleet["run"]["vehicle_lcm_urls"].values())
for c in ("a", "b"):
    s = json.load(open(f"{work}/campaign-{c}/campaign.json"))["summary"]
    assert s["passed"] == s["runs"] == 2, s
assert len(set(urls)) == len(urls) == 6, urls
print("two campaigns and a fleet at once:", ", ".join(u.split(":")[2].split("?")[0] for u in urls))
PY
