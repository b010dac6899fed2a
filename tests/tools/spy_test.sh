#!/usr/bin/env bash
# lcm-spy with our types (tools/spy): under a virtual X display (Xvfb), a short lockstep flight
# on its own LCM port, and lcm-spy (the packaged class, run by the harness
# AirtubeSpyCheck.java) listening to it. Every channel of the flight must be listed with its
# airtube type and no decode error; the screenshot (the channel list and the decoded STATE
# viewer) is kept in the build tree and must show more than a blank screen.
#   spy_test.sh SOURCE_DIR BUILD_DIR
set -euo pipefail
src=$1 bin=$2
# A port of its own (tools/lcm-lease): only this flight's channels.
[[ $# -ge 3 ]] || exec "$src/tools/lcm-lease" -- bash "$0" "$src" "$bin" {url}
url=$3
work="$bin/spy-test"
rm -rf "$work"; mkdir -p "$work"
fail() { echo "FAILED: $*" >&2; exit 1; }
command -v Xvfb >/dev/null || fail "Xvfb not installed (tools/setup installs xvfb)"
classpath="$("$src/tools/spy" --bin-dir "$bin" --print-classpath):$bin/airtube_spy_check.jar"

# A display of our own: Xvfb picks a free number and writes it to fd 3.
exec 3<> <(:)
Xvfb -displayfd 3 -screen 0 1280x1024x24 -nolisten tcp >"$work/xvfb.log" 2>&1 3>"$work/display" &
xvfb=$!
trap 'kill $xvfb 2>/dev/null || true; kill $flight 2>/dev/null || true' EXIT
for _ in $(seq 50); do [[ -s "$work/display" ]] && break; sleep 0.1; done
[[ -s "$work/display" ]] || fail "Xvfb did not start: $(cat "$work/xvfb.log")"
export DISPLAY=":$(head -1 "$work/display")"

prefix="AIRTUBE_SPY_"
# Paced so that the flight outlasts the spy's listening (about 14 s for the short route).
"$src/tools/lcm-flight" --bin-dir "$bin" --route "$src/tools/routes/short_test.toml" \
  --lcm-url "$url" --prefix "$prefix" --out "$work/run" --no-plots --quiet --max-rate 100 \
  >"$work/fly.log" 2>&1 &
flight=$!
expect=()
for ch in STATE TRUTH CONTROLLER_STATUS ESC_COMMAND ESC_TELEMETRY MOTOR_FORCES HEARTBEAT_SIM \
          HEARTBEAT_FC HEARTBEAT_HIL; do
  expect+=(--expect "$prefix$ch")
done
sleep 2
rc=0
java -Djava.net.preferIPv4Stack=true -Xmx256m -cp "$classpath" lcm.spy.AirtubeSpyCheck \
  --lcm-url "$url" --seconds 6 --view "${prefix}STATE" --screenshot "$work/lcm-spy.png" \
  "${expect[@]}" >"$work/spy.out" 2>"$work/spy.err" || rc=$?
cat "$work/spy.out"
[[ $rc -eq 0 ]] || fail "lcm-spy did not decode every channel (rc $rc): $(cat "$work/spy.err")"
grep -q "channel ${prefix}STATE type airtube.vehicle_state_t" "$work/spy.out" || fail "no STATE line"
wait "$flight" || fail "the flight failed: $(cat "$work/fly.log")"
/usr/bin/python3 - "$work/lcm-spy.png" <<'PY' || fail "the screenshot looks blank"
import sys
import matplotlib.image as mpimg
import numpy as np
img = mpimg.imread(sys.argv[1])
colours = len(np.unique((img[..., :3] * 255).astype(np.uint8).reshape(-1, 3), axis=0))
dark = float((img[..., :3].mean(axis=2) < 0.5).mean())
print(f"screenshot {img.shape[1]}x{img.shape[0]}: {colours} colours, {100 * dark:.1f} % dark pixels (text)")
assert colours > 20 and dark > 0.002, (colours, dark)
PY
echo "spy test: passed (screenshot $work/lcm-spy.png)"
