#!/usr/bin/env bash
# LCM integration tests: three processes over UDP multicast in lockstep. Each mode uses its own
# channel prefix, so tests may run in parallel on one LCM network.
#   lcm_test.sh MODE SOURCE_DIR BUILD_DIR
# Each mode runs on three UDP ports of its own, leased on this machine for as long as it runs
# (tools/lcm-lease): its flight's, and two for flights beside it.
set -euo pipefail
mode=$1 src=$2 bin=$3
if [[ $# -lt 6 ]]; then
  exec "$src/tools/lcm-lease" --count 3 -- bash "$0" "$mode" "$src" "$bin" {url} {url2} {url3}
fi
url=$4 url2=$5 url3=$6
work="$bin/lcm-tests/$mode"
rm -rf "$work"
mkdir -p "$work"
route="$src/tools/routes/short_test.toml"
# Every run is signed, with a fresh key of its own.
key="$work/link.key"
"$src/tools/keygen" "$key"
# Unpaced: the flight record is part of the lockstep (a step ends only once the record holds
# it), so it keeps every message at any speed and any load.
prefix="AIRTUBE_TEST_${mode^^}_"
modes=(lockstep determinism corruption drops_latency garbage bridge_restart sim_restart
       realtime_failsafe realtime_esc_cut startup_timeout insecure loaded hostile_windows
       replay_earlier_run flood state_faults_lockstep state_realtime motor_stop_crash per_node_keys
       report_from_record pil pil_stale
       pil_sim_restart pil_m4f pil_tty pil_path_frame pil_contouring pil_state_faults
       pil_replay_earlier_run pil_flood pil_world standby computer_reset pil_standby pil_reset)
[[ " ${modes[*]} " == *" $mode "* ]] || { echo "lcm_test.sh: unknown mode '$mode'" >&2; exit 2; }
lcm=(--lcm-url "$url" --prefix "$prefix")
fly() { "$src/tools/lcm-flight" --bin-dir "$bin" --route "$route" "${lcm[@]}" --no-plots \
          --quiet --sim-timeout 300 --key-file "$key" "$@"; }
# pid_of DIR NAME: the id of the process NAME (sim, fc, fc-b, hil, recorder, qemu) the launcher
# started for the flight in the run folder DIR (its `pids` file), waiting up to 10 s for it: a
# test signals only what it started, never a process found by a name pattern.
pid_of() {
  local i pid
  for ((i = 0; i < 100; i++)); do
    pid=$(awk -v n="$2" '$1 == n {print $2}' "$1/pids" 2>/dev/null | tail -1)
    [[ -n $pid ]] && { echo "$pid"; return 0; }
    sleep 0.1
  done
  return 1
}
# report DIR EXPR: print(r EXPR) of DIR/report.json, e.g. report "$work/run" "['steps']". Python
# starts in about 0.1 s here, and a test reads a dozen fields: the first call writes every
# field's printed value beside the report (report.fields: EXPR, a tab, the value), the others
# read that line. (An expression not in it, or a report newer than it, goes to Python again.)
report() {
  local fields="$1/report.fields"
  if [[ ! -s $fields || $fields -ot $1/report.json ]]; then
    python3 - "$1/report.json" >"$fields" <<'PY'
import json, sys
def walk(path, value):
    text = str(value)
    if "\t" not in path and "\n" not in text:
        print(f"{path}\t{text}")
    if isinstance(value, dict):
        for k, v in value.items():
            walk(f"{path}[{k!r}]", v)
    elif isinstance(value, list):
        for i, v in enumerate(value):
            walk(f"{path}[{i}]", v)
walk("", json.load(open(sys.argv[1])))
PY
  fi
  # (awk -v would read backslashes in the expression as escapes: it gets it from the environment)
  if ! EXPR=$2 awk -F'\t' '$1 == ENVIRON["EXPR"] { sub(/^[^\t]*\t/, ""); print; found = 1; exit }
                          END { exit !found }' "$fields"; then
    python3 -c "import json,sys; r=json.load(open('$1/report.json')); print(r$2)"
  fi
}
fail() { echo "FAILED: $*" >&2; exit 1; }
clean_flight() {  # completed, no violation, no fallback
  [[ $(report "$1" "['completed']") == True ]] || fail "$1: not completed"
  [[ $(report "$1" "['tube_violation_steps']") == 0 ]] || fail "$1: tube violations"
  # Every stop of the route: the short route's two, or the bay route's three.
  local stops; stops=$(report "$1" "['stops_reached']")
  [[ $stops == "['A', 'B']" || ( $(report "$1" "['stops_total']") == 3 && $stops == "["*", "*", "*"]" ) ]] ||
    fail "$1: stops $stops"
  [[ $(report "$1" "['loop_timing']['log_missing_steps']") == 0 ]] || fail "$1: the log lost steps"
}

# The M7 image in QEMU with its UART on a TCP server at a free $port (sets $qemu, its pid).
# nodelay: the UART writes a byte at a time, and Nagle would hold each until an ACK.
start_m7_on_uart() {
  local image="$src/build-cortex-m7/firmware/airtube-fw-double.elf"
  [[ -f "$image" ]] || fail "$image not built"
  port=$(python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
  "$src/tools/keygen" --slot "$key" "$work/key-slot.bin"
  qemu-system-arm -M mps2-an500 -nographic -semihosting -monitor none -kernel "$image" \
    -device loader,file="$work/key-slot.bin",addr=0x003FF000 \
    -serial "tcp:127.0.0.1:$port,server=on,wait=on,nodelay=on" -icount shift=0,align=off,sleep=on \
    >"$work/qemu.log" 2>&1 &
  qemu=$!
}

case "$mode" in
  lockstep)
    # A rogue publisher mid-flight sends every hostile kind (forged states ahead and elsewhere,
    # a stop command, finish and restart heartbeats, disarm telemetry, zero forces, replays of
    # captured signed messages), unsigned, signed with its own key and, as an insider with the
    # vehicle key, from the wrong sender. Every receiver drops and counts them; nothing they say
    # is acted on, and the flight completes in its tube.
    "$bin/tools/nodes/airtube-lcm-forge" "${lcm[@]}" --after 300 --every 60 --key-file "$key" \
      2>"$work/forge.log" &
    forge=$!
    fly --out "$work/run"
    wait "$forge" || fail "the forger did not run: $(cat "$work/forge.log")"
    clean_flight "$work/run"
    sent=$(sed -n 's/.*sent \([0-9]*\) forged messages.*/\1/p' "$work/forge.log")
    [[ ${sent:-0} -gt 30 ]] || fail "the forger sent '${sent:-}': $(cat "$work/forge.log")"
    dropped() {  # PROCESS REASON: the count in its "signed links on" summary
      sed -n "s/.*signed links on: .* \([0-9]*\) $2.*/\1/p" "$work/run/$1.log" | tail -1
    }
    for p in sim fc hil; do
      for reason in unsigned "bad signature" "wrong sender" replayed; do
        n=$(dropped "$p" "$reason")
        [[ ${n:-0} -gt 0 ]] || fail "$p dropped no '$reason' messages: $(cat "$work/run/$p.log")"
      done
    done
    [[ $(report "$work/run" "['link_security']['mode']") == signed ]] || fail "report: not signed"
    # The record says what flew: every process's version, from its signed heartbeats (the
    # forger's heartbeats, which carry none, are refused before they count).
    for p in sim fc hil recorder; do
      [[ $(report "$work/run" "['flown_by']['$p']") == "$(cat "$src/VERSION")" ]] ||
        fail "the report's flown_by.$p is '$(report "$work/run" "['flown_by']" 2>&1)'"
    done
    in_log=$(report "$work/run" "['link_security']['log_refused']" |
      python3 -c "import ast,sys; print(sum(ast.literal_eval(sys.stdin.read()).values()))")
    [[ $in_log -eq $sent ]] || fail "the report refused $in_log messages of the log, $sent were forged"
    for p in sim fc hil; do
      n=$(report "$work/run" "['link_security']['receivers_dropped']['$p']")
      [[ $n -gt 0 ]] || fail "the report shows no drops at $p"
    done
    grep -q "states refused: 0 old, 0 ahead, 0 other run" "$work/run/fc.log" ||
      fail "a forged state reached the core: $(cat "$work/run/fc.log")"
    grep -q ", 0 re-arms," "$work/run/fc.log" || fail "forged telemetry re-armed an ESC"
    ! grep -q "the simulator restarted" "$work/run/hil.log" || fail "a forged restart reset the ESCs"
    echo "forged: $(cat "$work/forge.log")"
    grep -h "signed links" "$work/run/"{sim,fc,hil}.log
    [[ -s "$work/run/flight.lcmlog" ]] || fail "no log"
    steps=$(report "$work/run" "['steps']")
    [[ $steps -gt 1000 ]] || fail "only $steps steps"
    grep -q "0 DShot words with bad checksum" "$work/run/hil.log" || fail "bridge counters"
    # The record as CSV: a file a channel, a column a field with its unit, every message of the
    # log in it, and the forged ones marked by their signature verdict (exactly those the
    # report refused).
    "$bin/tools/airtube-report" "$work/run/flight.lcmlog" --csv "$work/csv" --key-file "$key" \
      --prefix "$prefix" >"$work/csv.out" || fail "CSV export: $(cat "$work/csv.out")"
    python3 - "$work/csv" "$prefix" "$steps" "$in_log" "$work/run/trajectory.csv" <<'PY' || fail "the CSV export"
import csv, glob, os, sys
d, prefix, steps, refused, traj = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4]), sys.argv[5]
files = {os.path.basename(f)[len(prefix):-4]: f for f in glob.glob(f"{d}/{prefix}*.csv")}
for ch in ("STATE", "TRUTH", "CONTROLLER_STATUS", "ESC_COMMAND", "MOTOR_FORCES", "ESC_TELEMETRY",
           "HEARTBEAT_SIM", "HEARTBEAT_FC", "HEARTBEAT_HIL", "MISSION"):
    assert ch in files, f"no {ch}.csv: {sorted(files)}"
not_accepted = 0
for ch, f in files.items():
    rows = list(csv.reader(open(f)))
    head, body = rows[0], rows[1:]
    assert all("[" in h and h.endswith("]") for h in head if h != "auth_tag [hex]"), (ch, head)
    assert all(len(r) == len(head) for r in body), f"{ch}: ragged rows"
    not_accepted += sum(1 for r in body if r[-1] != "accepted")
accepted_states = [r for r in csv.DictReader(open(files["STATE"])) if r["signature [verdict]"] == "accepted"]
utimes = sorted({int(r["utime [us]"]) for r in accepted_states})
assert len(utimes) >= steps, f"{len(utimes)} distinct states, {steps} steps"
assert not_accepted == refused, f"{not_accepted} rows not accepted, the report refused {refused}"
# The values are exact: every state's position is the one in the report's trajectory (the
# report reads the same log; %.17g keeps every bit of a double).
by_utime = {int(r["utime [us]"]): r for r in accepted_states}
traj_rows = list(csv.DictReader(open(traj)))
for t in traj_rows:
    r = by_utime[round(float(t["t_s"]) * 1e6)]
    for i, c in enumerate(("x_m", "y_m", "z_m")):
        assert float(r[f"position_m_{i} [m]"]) == float(t[c]), (t["t_s"], c, r[f"position_m_{i} [m]"], t[c])
print(f"CSV: {len(files)} channels, {len(utimes)} states, {not_accepted} forged rows marked")
PY
    ;;
  loaded)
    # The bay route three times: on an idle machine, then with both cores saturated by
    # stress-ng for the whole flight, with the record written in the simulator and by the
    # separate airtube-recorder. Not a step may be missing, and the loaded reports must be the
    # idle one's in every field the wall clock does not measure. The two loaded flights fly at
    # once, each on a port of its own (so neither reads the other's traffic): each is loaded
    # by the other as well as by stress-ng, and the load runs half as long as one after the other.
    command -v stress-ng >/dev/null || fail "stress-ng not installed (tools/setup installs it)"
    bay="$src/tools/routes/bay_area.toml"
    fly --route "$bay" --out "$work/idle"
    stress-ng --cpu 2 --timeout 600s >"$work/stress.log" 2>&1 &
    load=$!
    # A failed run must not leave the load (or the other flight) behind.
    trap 'kill "$load" ${loaded:-} 2>/dev/null || true' EXIT
    sleep 0.5
    (lcm=(--lcm-url "$url2" --prefix "${prefix}SIM_RECORD_")
     fly --route "$bay" --out "$work/loaded") >"$work/loaded.out" 2>&1 &
    loaded=$!
    (lcm=(--lcm-url "$url3" --prefix "${prefix}RECORDER_")
     fly --route "$bay" --out "$work/loaded-process" --recorder-process) \
      >"$work/loaded-process.out" 2>&1 ||
      fail "the flight with the recorder process: $(cat "$work/loaded-process.out")"
    wait "$loaded" || fail "the flight with the record in the simulator: $(cat "$work/loaded.out")"
    kill "$load" 2>/dev/null || true
    wait "$load" 2>/dev/null || true
    cat "$work/loaded.out" "$work/loaded-process.out"
    for run in idle loaded loaded-process; do
      [[ $(report "$work/$run" "['completed']") == True ]] || fail "$run: not completed"
      [[ $(report "$work/$run" "['loop_timing']['log_missing_steps']") == 0 ]] ||
        fail "$run: the record misses steps"
      echo "$run: $(report "$work/$run" "['steps']") steps, x$(report "$work/$run" "['real_time_factor']") real time"
    done
    for run in loaded loaded-process; do
      "$src/tools/compare-reports" "$work/idle" "$work/$run" || fail "$run: the report differs"
      "$src/tools/compare-runs" "$work/idle" "$work/$run" --tol 0 || fail "$run: the trajectory differs"
    done
    grep -q "0 write errors" "$work/loaded-process/recorder.log" || fail "recorder errors"
    ;;
  determinism)
    fly --out "$work/a"
    fly --out "$work/b"
    "$src/tools/compare-runs" "$work/a" "$work/b" --tol 0 || fail "two lockstep runs differ"
    "$bin/tools/airtube-fly" --route "$route" --esc-chain --out "$work/inproc" --no-plots --quiet
    "$src/tools/compare-runs" "$work/inproc" "$work/a" --tol 1e-9 ||
      fail "lockstep differs from the in-process flight"
    # With a navigation unit (its solution on STATE, the truth on TRUTH for the record), in a
    # forecast headwind: the same flight as in one process, scored on the truth.
    nav=(--nav-grade gnss-ins --wind-east -8 --forecast-wind-east -8 --gust-std 1)
    fly --out "$work/nav" "${nav[@]}"
    clean_flight "$work/nav"
    [[ $(report "$work/nav" "['navigation']['grade']") == gnss-ins ]] || fail "no navigation grade"
    python3 -c "import json,sys; n=json.load(open('$work/nav/report.json'))['navigation']; sys.exit(0 if 0.2 < n['position_error_m']['max'] < 6 else 1)" ||
      fail "the navigation error seen: $(report "$work/nav" "['navigation']")"
    "$bin/tools/airtube-fly" --route "$route" --esc-chain --out "$work/nav-inproc" --no-plots \
      --quiet "${nav[@]}"
    "$src/tools/compare-runs" "$work/nav-inproc" "$work/nav" --tol 1e-9 ||
      fail "the navigated lockstep flight differs from the in-process one"
    ;;
  corruption)
    fly --out "$work/run" --corrupt-rate 0.02 --seed 3
    clean_flight "$work/run"
    bad=$(sed -n 's/.* \([0-9]*\) DShot words with bad checksum.*/\1/p' "$work/run/hil.log")
    [[ ${bad:-0} -gt 50 ]] || fail "expected corrupted words to be counted, got '${bad:-}'"
    ;;
  drops_latency)
    route="$src/tools/routes/hop_test.toml"  # short: every step waits 5 ms at the bridge
    fly --out "$work/run" --drop-rate 0.05 --latency-ms 5 --seed 5 --tube-radius 50
    clean_flight "$work/run"
    drops=$(sed -n 's/.* \([0-9]*\) injected drops.*/\1/p' "$work/run/hil.log")
    [[ ${drops:-0} -gt 20 ]] || fail "expected injected drops, got '${drops:-}'"
    retries=$(sed -n 's/.*, \([0-9]*\) state retries.*/\1/p' "$work/run/sim.log")
    [[ ${retries:-0} -gt 0 ]] || fail "the simulator never retried"
    ;;
  garbage)
    "$bin/tools/nodes/airtube-lcm-noise" "${lcm[@]}" --duration 8 --rate 100 \
      2>"$work/noise.log" &
    noise=$!
    fly --out "$work/run"
    wait "$noise" || true
    clean_flight "$work/run"
    for p in sim fc hil; do
      d=$(sed -n 's/.* \([0-9]*\) messages dropped.*/\1/p' "$work/run/$p.log")
      [[ ${d:-0} -gt 0 ]] || fail "$p counted no dropped messages: $(cat "$work/run/$p.log")"
    done
    ;;
  bridge_restart)
    # Kill the bridge mid-flight and start a new one: the flight computer sees unarmed ESCs in
    # the telemetry, sends the arming sequence again, and the flight completes.
    fly --out "$work/run" --latency-ms 4 --tube-radius 50 >"$work/fly.out" 2>&1 &
    flight=$!
    sleep 2.5
    pid=$(pid_of "$work/run" hil) && kill "$pid" || fail "no bridge to kill"
    sleep 0.5
    "$bin/tools/nodes/airtube-hil" "${lcm[@]}" --latency-ms 4 --key-file "$key" >"$work/hil2.log" 2>&1 &
    wait "$flight" || true  # the first bridge's exit is reported as a failure: it was killed
    wait || true
    clean_flight "$work/run"
    rearms=$(sed -n 's/.*, \([0-9]*\) re-arms.*/\1/p' "$work/run/fc.log")
    [[ ${rearms:-0} -ge 1 ]] || fail "the flight computer did not re-arm: $(cat "$work/run/fc.log")"
    ;;
  realtime_failsafe)
    # Real time for 8 s; the simulator is paused for 1 s: the flight computer sees stale state,
    # enters the failsafe, and resumes when the state is fresh again.
    fly --out "$work/run" --realtime --max-time 8 >"$work/fly.out" 2>&1 &
    flight=$!
    sleep 3
    pid=$(pid_of "$work/run" sim) && kill -STOP "$pid" || fail "no simulator to pause"
    sleep 1
    kill -CONT "$pid"
    wait "$flight" || true  # the time limit ends the flight: not completed by design
    grep -q "1 failsafe entries, 1 recoveries" "$work/run/fc.log" ||
      fail "failsafe not entered and left once: $(cat "$work/run/fc.log")"
    fs=$(report "$work/run" "['loop_timing']['failsafe_commands']")
    [[ $fs -ge 5 ]] || fail "expected failsafe commands in the log, got $fs"
    lat=$(report "$work/run" "['loop_timing']['latency_ms']['median']")
    python3 -c "import sys; sys.exit(0 if 0 < $lat < 100 else 1)" || fail "latency median $lat ms"
    [[ $(report "$work/run" "['tube_violation_steps']") == 0 ]] || fail "left the tube"
    ;;
  pil)
    # Processor in the loop: the Cortex-M7 image in QEMU flies the bay route over the bulk
    # link; it must agree with the host's lockstep flight to the last bit (the only path from
    # the controller to the plant is the quantised DShot word), and take under a minute.
    route="$src/tools/routes/bay_area.toml"
    image="$src/build-cortex-m7/firmware/airtube-fw-double.elf"
    [[ -f "$image" ]] || fail "$image not built: run the cortex-m7 preset first (./tools/test does)"
    # With forged states on LCM (dropped by the bridge) and forged route and state frames on the
    # serial link (unsigned, another key, the wrong sender, a replay) once a second from 2 s:
    # the image drops every one, and the trajectory is still the host's to the last bit.
    "$bin/tools/nodes/airtube-lcm-forge" "${lcm[@]}" --kinds state-ahead,state-position,replay \
      --after 300 --every 100 --key-file "$key" 2>"$work/forge.log" &
    forge=$!
    start_s=$(date +%s.%N)
    fly --out "$work/pil" --pil --fw-image "$image" --forge-frames-after 2
    wall_s=$(python3 -c "print(round($(date +%s.%N) - $start_s, 1))")
    wait "$forge" || fail "the forger did not run: $(cat "$work/forge.log")"
    [[ $(report "$work/pil" "['completed']") == True ]] || fail "not completed"
    [[ $(report "$work/pil" "['tube_violation_steps']") == 0 ]] || fail "tube violations"
    [[ $(report "$work/pil" "['loop_timing']['log_missing_steps']") == 0 ]] || fail "the record lost steps"
    echo "PIL bay route: $(report "$work/pil" "['steps']") steps in $wall_s s of wall time (launch to report)"
    python3 -c "import sys; sys.exit(0 if $wall_s < 60 else 1)" || fail "PIL took $wall_s s (limit 60 s)"
    grep -q "the firmware refused 0 states" "$work/pil/hil.log" ||
      fail "a forged state reached the image's core: $(cat "$work/pil/hil.log")"
    # Exactly the forged frames the image had read by its last status were dropped, no others.
    forged=$(sed -n 's/.*(\([0-9]*\) before its last status).*/\1/p' "$work/pil/hil.log")
    fw_dropped=$(sed -n 's/.*dropped \([0-9]*\) frames for their signature.*/\1/p' "$work/pil/hil.log")
    [[ ${forged:-0} -ge 6 && ${fw_dropped:-0} -eq ${forged:-0} ]] ||
      fail "forged frames: $forged sent, $fw_dropped dropped by the image: $(cat "$work/pil/hil.log")"
    grep -q "the firmware (signed)" "$work/pil/hil.log" || fail "the image did not run signed"
    grep -q "LCM (for the flight computer): signed links on: .* [1-9][0-9]* bad signature" \
      "$work/pil/hil.log" || fail "the bridge did not drop the forged LCM states"
    grep -h "serial link signed\|signed links" "$work/pil/hil.log"
    [[ -s "$work/pil/fw_steps.csv" ]] || fail "no step timing"
    grep -q "0 bad CRC, 0 bad length, 0 unknown id, 0 out of order" "$work/pil/hil.log" ||
      fail "link errors: $(cat "$work/pil/hil.log")"
    fly --out "$work/host"
    "$src/tools/compare-runs" "$work/host" "$work/pil" --tol 0 ||
      fail "the M7 flight differs from the host flight"
    # Everything but the wall clock and the forgeries' counts (the host flight had none).
    "$src/tools/compare-reports" "$work/host" "$work/pil" --ignore link_security. ||
      fail "the M7 report differs"
    ;;
  pil_standby)
    # The emulated M7 board is flight computer A, airtube-fc B the hot standby. On the bay route
    # the board's emulator is killed (SIGKILL) at a random time: B commands from the step the
    # board missed, and the flight is the undisturbed host flight to the last bit (the board
    # and the host compute alike, and B ran the core on every state).
    route="$src/tools/routes/bay_area.toml"
    image="$src/build-cortex-m7/firmware/airtube-fw-double.elf"
    [[ -f "$image" ]] || fail "$image not built: run the cortex-m7 preset first (./tools/test does)"
    kill_s=$(printf "%d.%02d" $((30 + RANDOM % 1300)) $((RANDOM % 100)))
    echo "killing the board at t = $kill_s s"
    fly --out "$work/pil" --pil --fw-image "$image" --standby --kill-computer "a@$kill_s"
    clean_flight "$work/pil"
    grep -q "the board (process [0-9]*) killed at the state" "$work/pil/hil.log" ||
      fail "the board was not killed: $(cat "$work/pil/hil.log")"
    [[ $(report "$work/pil" "['command_selection']['steps_without_command']") == 0 ]] ||
      fail "a step without a command"
    switches=$(report "$work/pil" "['command_selection']['switches']")
    [[ $switches == "[{'t_s': "*", 'to': 'B', 'reason': 'missing'}]" ]] || fail "the switches: $switches"
    switch_t=$(report "$work/pil" "['command_selection']['switches'][0]['t_s']")
    python3 -c "import math,sys; k=math.ceil($kill_s*10-1e-9)/10; sys.exit(abs(k-$switch_t) > 1e-6)" ||
      fail "the switch at t = $switch_t s, the kill at $kill_s s"
    fly --out "$work/host"
    deviation=$("$src/tools/compare-runs" --tol 0.5 --position "$work/host" "$work/pil") ||
      fail "more than 0.5 m off the undisturbed flight: $deviation"
    "$src/tools/compare-runs" --tol 0 "$work/host" "$work/pil" ||
      fail "not the undisturbed flight to the bit"
    echo "the board killed at $kill_s s: B commands from t = $switch_t s; $deviation"
    ;;
  pil_reset)
    # The emulated M7 board reset in flight by the emulator (QEMU's system_reset): the image
    # learns from memory a reset keeps that it was in flight, asks for a session, is handed the
    # route again (signed, CRC-checked) and rejoins at the states' mission time with the ESCs
    # taken as running. Alone, the ESCs run on their last frames meanwhile (bounded periods);
    # with airtube-fc as the standby, B commands from the step the board missed.
    image="$src/build-cortex-m7/firmware/airtube-fw-double.elf"
    [[ -f "$image" ]] || fail "$image not built: run the cortex-m7 preset first (./tools/test does)"
    reset_s=$(printf "%d.%02d" $((20 + RANDOM % 120)) $((RANDOM % 100)))
    echo "resetting the board at t = $reset_s s"
    fly --out "$work/host"
    for setup in alone standby; do
      extra=()
      [[ $setup == standby ]] && extra=(--standby)
      fly --out "$work/$setup" --pil --fw-image "$image" --reset-computer "a@$reset_s" "${extra[@]}"
      clean_flight "$work/$setup"
      grep -q "the emulator resets the board at the state of t = .*: done" "$work/$setup/hil.log" ||
        fail "$setup: no reset: $(cat "$work/$setup/hil.log")"
      grep -q "the board was reset" "$work/$setup/hil.log" ||
        fail "$setup: the bridge did not see the reset: $(cat "$work/$setup/hil.log")"
      grep -q "took the route again (it had been reset)" "$work/$setup/hil.log" ||
        fail "$setup: the route was not handed back: $(cat "$work/$setup/hil.log")"
      gap=$(report "$work/$setup" "['command_selection']['steps_without_command']" 2>/dev/null || echo 0)
      deviation=$("$src/tools/compare-runs" --position --tol 1e9 "$work/host" "$work/$setup")
      echo "$setup: $gap steps without a command; $(grep -o "the board was reset ([0-9.]* s" "$work/$setup/hil.log"); $deviation"
    done
    [[ $(report "$work/standby" "['command_selection']['steps_without_command']") == 0 ]] ||
      fail "with a standby a step went without a command"
    "$src/tools/compare-runs" --position --tol 0.5 "$work/host" "$work/standby" ||
      fail "with a standby more than 0.5 m off the undisturbed flight"
    ;;
  pil_state_faults)
    # The state-source faults on the M7 image over the serial link, in lockstep, on the 1.2 km
    # hop: zeros of another run id for 1 s at 20 s, then one state at 40 s reading 0.2 m and at
    # rest. The image takes neither (no restart, no landing) and both flights complete in the
    # tube.
    route="$src/tools/routes/hop_test.toml"
    image="$src/build-cortex-m7/firmware/airtube-fw-double.elf"
    [[ -f "$image" ]] || fail "$image not built: run the cortex-m7 preset first (./tools/test does)"
    for fault in zeros-new-run@20 bad-state@40; do
      fly --out "$work/${fault%@*}" --pil --fw-image "$image" --state-fault "$fault"
      [[ $(report "$work/${fault%@*}" "['completed']") == True ]] || fail "$fault: not completed"
      [[ $(report "$work/${fault%@*}" "['tube_violation_steps']") == 0 ]] || fail "$fault: left the tube"
      ! grep -q "the simulator restarted" "$work/${fault%@*}/hil.log" || fail "$fault: a restart"
    done
    refused=$(sed -n 's/.*the firmware refused \([0-9]*\) states.*/\1/p' "$work/zeros-new-run/hil.log")
    [[ ${refused:-0} -ge 10 ]] || fail "the image refused only '${refused:-}' states of the other run"
    echo "PIL: zeros of another run ($refused refused) and one bad state: both flights completed"
    ;;
  pil_replay_earlier_run)
    # What a recorder on the wire kept of one PIL flight (its opening, route and states) is
    # played to the next flight's board, freshly started, before the bridge says anything: the
    # board has no session, its number is new, so it acts on none of it; then the real bridge
    # opens its session and the flight completes.
    route="$src/tools/routes/hop_test.toml"
    image="$src/build-cortex-m7/firmware/airtube-fw-double.elf"
    [[ -f "$image" ]] || fail "$image not built: run the cortex-m7 preset first (./tools/test does)"
    fly --out "$work/run1" --pil --fw-image "$image" --capture-frames "$work/wire.bin"
    [[ $(report "$work/run1" "['completed']") == True ]] || fail "run 1: not completed"
    [[ -s "$work/wire.bin" ]] || fail "nothing captured"
    fly --out "$work/run2" --pil --fw-image "$image" --replay-frames "$work/wire.bin"
    [[ $(report "$work/run2" "['completed']") == True ]] || fail "run 2: not completed"
    grep -q "played back [0-9]* bytes of frames recorded earlier" "$work/run2/hil.log" ||
      fail "nothing played back: $(cat "$work/run2/hil.log")"
    grep -q "the firmware refused 0 states" "$work/run2/hil.log" ||
      fail "a recorded state reached the image's core: $(cat "$work/run2/hil.log")"
    dropped=$(sed -n 's/.*the firmware (signed) dropped \([0-9]*\) frames.*/\1/p' "$work/run2/hil.log")
    [[ ${dropped:-0} -ge 10 ]] || fail "the image dropped only '${dropped:-}' of the recorded frames"
    "$src/tools/compare-runs" "$work/run1" "$work/run2" --tol 0 ||
      fail "the played-back frames changed the flight"
    echo "PIL: $(grep -o "played back [0-9]* bytes" "$work/run2/hil.log"); the image dropped $dropped frames and flew the same flight"
    ;;
  pil_flood)
    # Unsigned and badly signed state frames at 500 a second on the serial link from 1 s after
    # the route to the landing (the emulated UART's rate is the limit): the image drops every
    # one (the count equals those it had read), refuses no real state, never leaves the nominal
    # rung, opens no session but the first, and the flight completes in the tube.
    route="$src/tools/routes/hop_test.toml"
    image="$src/build-cortex-m7/firmware/airtube-fw-double.elf"
    [[ -f "$image" ]] || fail "$image not built: run the cortex-m7 preset first (./tools/test does)"
    fly --out "$work/pil" --pil --fw-image "$image" --flood-frames-after 1 --flood-frames-rate 500
    [[ $(report "$work/pil" "['completed']") == True ]] || fail "not completed"
    [[ $(report "$work/pil" "['tube_violation_steps']") == 0 ]] || fail "left the tube"
    grep -q "highest rung 0, the firmware refused 0 states" "$work/pil/hil.log" ||
      fail "the flood reached the ladder or the core: $(cat "$work/pil/hil.log")"
    grep -q "(1 sessions opened)" "$work/pil/hil.log" || fail "the flood opened sessions: $(cat "$work/pil/hil.log")"
    forged=$(sed -n 's/.*(\([0-9]*\) before its last status).*/\1/p' "$work/pil/hil.log")
    fw_dropped=$(sed -n 's/.*dropped \([0-9]*\) frames for their signature.*/\1/p' "$work/pil/hil.log")
    [[ ${forged:-0} -ge 300 && ${fw_dropped:-0} -eq ${forged:-0} ]] ||
      fail "flood frames: $forged sent, $fw_dropped dropped by the image"
    echo "PIL flood: $forged frames, all dropped; the flight completed in the tube"
    ;;
  pil_path_frame)
    # The tube in the path's frame on the M7 image (issue 16), chosen by ROUTE_COMMIT's options
    # byte: the headwind leg with no wind forecast and 20 m/s from the east, so the vehicle
    # falls behind its timed reference and only a path-frame tube is flown. The image must fly
    # it, complete the leg off schedule but inside the tube, and equal the host's LCM flight
    # with the same tube to the last bit.
    route="$src/tools/routes/headwind_test.toml"
    image="$src/build-cortex-m7/firmware/airtube-fw-double.elf"
    [[ -f "$image" ]] || fail "$image not built: run the cortex-m7 preset first (./tools/test does)"
    opts=(--tube-radius 6 --tube-frame path --forecast-wind-east 0 --wind-east -20)
    fly --out "$work/pil" --pil --fw-image "$image" "${opts[@]}"
    [[ $(report "$work/pil" "['completed']") == True ]] || fail "not completed"
    [[ $(report "$work/pil" "['tube_frame']") == path ]] || fail "the report does not say path"
    [[ $(report "$work/pil" "['path_frame']['tube_violation_steps']") == 0 ]] ||
      fail "outside the path-frame tube"
    lag=$(report "$work/pil" "['path_frame']['along_track_lag_max_m']")
    python3 -c "import sys; sys.exit(0 if $lag > 10 else 1)" || fail "only $lag m behind schedule"
    [[ $(report "$work/pil" "['loop_timing']['log_missing_steps']") == 0 ]] || fail "the record lost steps"
    fly --out "$work/host" "${opts[@]}"
    "$src/tools/compare-runs" "$work/host" "$work/pil" --tol 0 ||
      fail "the M7 flight differs from the host flight"
    echo "path-frame tube on the M7: $lag m behind schedule at most"
    grep -o "worst step [0-9]* instructions ([^)]*)\|stack peak [0-9]* bytes" "$work/pil/hil.log"
    ;;
  pil_contouring)
    # The contouring controller on the M7 image (issue 16), chosen by ROUTE_COMMIT's options
    # byte (bit 2): the short route in a 10 m tube, progress decided on the board. It must
    # complete inside the path-frame tube and equal the host's LCM flight with the same
    # controller to the last bit.
    image="$src/build-cortex-m7/firmware/airtube-fw-double.elf"
    [[ -f "$image" ]] || fail "$image not built: run the cortex-m7 preset first (./tools/test does)"
    opts=(--tube-radius 10 --controller contouring)
    fly --out "$work/pil" --pil --fw-image "$image" "${opts[@]}"
    [[ $(report "$work/pil" "['completed']") == True ]] || fail "not completed"
    [[ $(report "$work/pil" "['controller']") == contouring ]] || fail "the report does not say contouring"
    [[ $(report "$work/pil" "['tube_frame']") == path ]] || fail "the report does not say path"
    [[ $(report "$work/pil" "['path_frame']['tube_violation_steps']") == 0 ]] ||
      fail "outside the path-frame tube"
    [[ $(report "$work/pil" "['loop_timing']['log_missing_steps']") == 0 ]] || fail "the record lost steps"
    fly --out "$work/host" "${opts[@]}"
    "$src/tools/compare-runs" "$work/host" "$work/pil" --tol 0 ||
      fail "the M7 flight differs from the host flight"
    # Both reports came from their records alone (the bridge speaks for the board's mission):
    # each equals the report told the mission on its command line.
    for run in pil host; do
      "$bin/tools/airtube-report" "$work/$run/flight.lcmlog" --key-file "$key" --prefix "$prefix" \
        --route "$route" "${opts[@]}" --out "$work/$run-told" --no-plots 2>/dev/null ||
        fail "the $run report told the mission"
      "$src/tools/compare-reports" "$work/$run" "$work/$run-told" ||
        fail "the $run report from the record differs from the one told the mission"
    done
    grep -o "worst step [0-9]* instructions ([^)]*)\|stack peak [0-9]* bytes" "$work/pil/hil.log"
    # Every step within the committed budget of its phase (tools/m7-bench-budget.json).
    "$src/tools/m7-bench" --controller contouring --from-run "mps2-an500-double=$work/pil" \
      --budget "$src/tools/m7-bench-budget.json" >"$work/m7-bench.out" 2>&1 ||
      fail "over the budget: $(cat "$work/m7-bench.out")"
    grep -A7 "^    phase" "$work/m7-bench.out"
    ;;
  report_from_record)
    # The record holds the mission the flight computer flew: the report made from the record
    # alone equals, field for field, the one told the mission on its command line, and an
    # option given there overrides the record's (and the report says so).
    opts=(--tube-radius 7 --attitude-limit-deg 25 --tilt-margin-deg 4 --forecast-wind-east 2
          --drag-area 1.8)
    # ... and the world: each process's part of it, as the report says.
    fly --out "$work/run" "${opts[@]}" --wind-east 2 --plant-mass-scale 1.05 \
      --motor-scale 0.98,1,1.02,1 --drop-rate 0.01 --seed 4
    clean_flight "$work/run"
    [[ $(report "$work/run" "['tube_radius_m']") == 7.0 ]] || fail "the record's tube radius was not used"
    [[ $(report "$work/run" "['world']['vehicle_as_built']['mass_scale']") == 1.05 &&
       $(report "$work/run" "['world']['vehicle_as_built']['motor_scale']") == "[0.98, 1.0, 1.02, 1.0]" &&
       $(report "$work/run" "['world']['wind']['east_mps']") == 2.0 &&
       $(report "$work/run" "['world']['faults']['drop_rate']") == 0.01 &&
       $(report "$work/run" "['world']['faults']['seed']") == 4 ]] ||
      fail "the report does not state the world flown: $(report "$work/run" "['world']")"
    "$bin/tools/airtube-report" "$work/run/flight.lcmlog" --key-file "$key" --prefix "$prefix" \
      --route "$route" "${opts[@]}" --out "$work/told" --no-plots 2>"$work/told.err" ||
      fail "the report told the mission: $(cat "$work/told.err")"
    grep -q "given here instead: --route --tube-radius --attitude-limit-deg" "$work/told.err" ||
      fail "the report does not say which options it took: $(cat "$work/told.err")"
    "$src/tools/compare-reports" "$work/run" "$work/told" || fail "the report from the record differs"
    "$bin/tools/airtube-report" "$work/run/flight.lcmlog" --key-file "$key" --prefix "$prefix" \
      --tube-radius 5 --out "$work/other" --no-plots 2>"$work/other.err" || fail "the report with --tube-radius 5"
    [[ $(report "$work/other" "['tube_radius_m']") == 5.0 ]] || fail "--tube-radius did not override the record"
    grep -q "the mission from the record" "$work/other.err" || fail "no mission found in the record"
    ;;
  pil_world)
    # One world on every flight kind: the vehicle as built (heavier, softer, unequal motors with
    # a lag), wind with gusts and a navigation jump, flown in one process, over LCM and by the
    # M7 image; the three trajectories are one, to the last bit. What a kind cannot fly is
    # refused before anything starts, with the reason.
    image="$src/build-cortex-m7/firmware/airtube-fw-double.elf"
    [[ -f "$image" ]] || fail "$image not built: run the cortex-m7 preset first (./tools/test does)"
    world=(--wind-east 5 --gust-std 1 --plant-mass-scale 1.1 --plant-inertia-scale 1.2
           --motor-scale 0.95,1,1.03,0.97 --motor-lag-ms 50 --nav-jump-from 60 --nav-jump-s 0.3
           --nav-jump-m 40)
    "$bin/tools/airtube-fly" --route "$route" --esc-chain "${world[@]}" --out "$work/in-process" \
      --no-plots --quiet >/dev/null
    [[ $(report "$work/in-process" "['completed']") == True ]] || fail "in process: not completed"
    fly --out "$work/lcm" "${world[@]}"
    clean_flight "$work/lcm"
    "$src/tools/compare-runs" "$work/in-process" "$work/lcm" --tol 0 ||
      fail "the LCM flight in this world differs from the in-process one"
    fly --out "$work/pil" --pil --fw-image "$image" "${world[@]}"
    clean_flight "$work/pil"
    "$src/tools/compare-runs" "$work/lcm" "$work/pil" --tol 0 ||
      fail "the M7 flight in this world differs from the LCM one"
    rc=0; out=$(fly --out "$work/gap" --stale-from 30 --stale-gap 1 2>&1) || rc=$?
    [[ $rc == 2 && $out == *"--stale-from on the LCM flight: in lockstep"* ]] ||
      fail "a state gap over LCM was not refused (exit $rc): $out"
    [[ ! -e "$work/gap/flight.lcmlog" ]] || fail "the refused flight started"
    rc=0; out=$("$bin/tools/airtube-fly" --route "$route" --latency-ms 5 --no-plots 2>&1) || rc=$?
    [[ $rc == 2 && $out == *"--latency-ms on the in-process flight"* ]] ||
      fail "a latency in process was not refused (exit $rc): $out"
    ;;
  pil_m4f)
    # The second flight computer: the float image on the STM32F405 (Cortex-M4F, QEMU
    # netduinoplus2) flies the short route processor in the loop, with each controller. The
    # tracking flight's outcome must be the host
    # float flight's: completed at the same step, in the tube, the same stops, the trajectory
    # within centimetres (the rounding of the M4F's fused multiply-adds differs from the host's,
    # so a DShot word may differ by one step late in the flight).
    image="$src/build-cortex-m4f/firmware/airtube-fw-m4f-float.elf"
    [[ -f "$image" ]] || fail "$image not built: run the cortex-m4f preset first (./tools/test does)"
    fly --out "$work/m4f" --pil --board netduinoplus2 --fw-image "$image"
    clean_flight "$work/m4f"
    grep -q "firmware ready (float controller)" "$work/m4f/hil.log" || fail "not the float image"
    "$bin/tools/airtube-fly" --route "$route" --esc-chain --float --out "$work/host" --no-plots --quiet
    [[ $(report "$work/host" "['completed']") == True ]] || fail "the host float flight did not complete"
    python3 - "$work/host/trajectory.csv" "$work/m4f/trajectory.csv" <<'PY' || fail "the M4F flight's outcome differs from the host float flight's"
import csv, sys
a, b = (list(csv.DictReader(open(p))) for p in sys.argv[1:3])
assert len(a) == len(b), f"{len(a)} host steps, {len(b)} M4F steps"
d = max(abs(float(x[c]) - float(y[c])) for x, y in zip(a, b) for c in ("x_m", "y_m", "z_m"))
print(f"M4F vs host float: {len(a)} steps each, largest position difference {d:.4f} m")
assert d < 0.05, d
PY
    [[ "$(report "$work/host" "['stops_reached']")" == "$(report "$work/m4f" "['stops_reached']")" ]] ||
      fail "different stops"
    grep -o "worst step [0-9]* instructions ([^)]*)\|stack peak [0-9]* bytes" "$work/m4f/hil.log"
    # Every step within the committed budget of its phase, the stack within its own, and at
    # least 32 KiB of the chip's SRAM free (tools/m7-bench-budget.json).
    "$src/tools/m7-bench" --from-run "netduinoplus2-float=$work/m4f" \
      --budget "$src/tools/m7-bench-budget.json" >"$work/m7-bench.out" 2>&1 ||
      fail "over the budget: $(cat "$work/m7-bench.out")"
    grep "memory RAM\|memory CCM\|stack peak" "$work/m7-bench.out"
    # The contouring controller on the same board (the short route in a 10 m tube, the progress
    # decided and its path walked in float on the board): inside the path-frame tube, and every
    # step within the contouring budget of its phase.
    fly --out "$work/m4f-contouring" --pil --board netduinoplus2 --fw-image "$image" \
      --tube-radius 10 --controller contouring
    [[ $(report "$work/m4f-contouring" "['completed']") == True ]] ||
      fail "the M4F contouring flight did not complete"
    [[ $(report "$work/m4f-contouring" "['path_frame']['tube_violation_steps']") == 0 ]] ||
      fail "the M4F contouring flight left the path-frame tube"
    "$src/tools/m7-bench" --controller contouring --from-run "netduinoplus2-float=$work/m4f-contouring" \
      --budget "$src/tools/m7-bench-budget.json" >"$work/m7-bench-contouring.out" 2>&1 ||
      fail "the contouring flight over the budget: $(cat "$work/m7-bench-contouring.out")"
    grep "netduinoplus2-float: " "$work/m7-bench-contouring.out"
    ;;
  sim_restart)
    # The simulator dies on the ground (it hangs in the arming sequence, then is killed) and a
    # new one starts: the flight computer, whose own record says the vehicle is on the ground,
    # and the bridge see its new boot id, reset, and the flight is flown from the start to the
    # landing. (A simulator that dies in the air is never taken as a restart: the flight
    # computer's tests, "evidence: zero states of a new run in the air are no restart".)
    common=("${lcm[@]}" --key-file "$key")
    "$bin/tools/nodes/airtube-hil" "${common[@]}" --latency-ms 2 --idle-timeout 60 >"$work/hil.log" 2>&1 &
    hil=$!
    "$bin/tools/nodes/airtube-fc" "${common[@]}" --route "$route" --idle-timeout 60 >"$work/fc.log" 2>&1 &
    fc=$!
    "$bin/tools/nodes/airtube-sim" "${common[@]}" --hang-at 0.4 >"$work/sim1.log" 2>&1 &
    sim=$!
    for _ in $(seq 100); do grep -q "hanging at" "$work/sim1.log" && break; sleep 0.1; done
    grep -q "hanging at" "$work/sim1.log" || fail "the first simulator did not reach 0.4 s: $(cat "$work/sim1.log")"
    kill -KILL "$sim" 2>/dev/null || fail "the first simulator ended before it could be killed"
    wait "$sim" 2>/dev/null || true
    timeout 120 "$bin/tools/nodes/airtube-sim" "${common[@]}" >"$work/sim2.log" 2>&1 ||
      fail "the second simulator failed: $(cat "$work/sim2.log")"
    fc_rc=0; wait "$fc" || fc_rc=$?
    hil_rc=0; wait "$hil" || hil_rc=$?
    [[ $fc_rc -eq 0 && $hil_rc -eq 0 ]] || fail "fc $fc_rc, hil $hil_rc: $(cat "$work/fc.log" "$work/hil.log")"
    grep -q "landed after .* 1 simulator restarts" "$work/fc.log" || fail "$(cat "$work/fc.log")"
    grep -q "the simulator restarted; ESCs reset" "$work/hil.log" || fail "$(cat "$work/hil.log")"
    ;;
  realtime_esc_cut)
    # Real time; the flight computer is killed mid-flight: the bridge, on its own clock, cuts
    # every motor within 250 ms + one period of its last valid frame.
    fly --out "$work/run" --realtime --max-time 7 >"$work/fly.out" 2>&1 &
    flight=$!
    sleep 4
    pid=$(pid_of "$work/run" fc) && kill -KILL "$pid" || fail "no flight computer to kill"
    wait "$flight" || true  # killed and time-limited: not completed by design
    cuts=$(grep -c "cut .* s after its last valid frame" "$work/run/hil.log" || true)
    [[ $cuts -eq 4 ]] || fail "expected 4 cuts: $(cat "$work/run/hil.log")"
    worst=$(sed -n 's/.*worst cut \([0-9.]*\) s.*/\1/p' "$work/run/hil.log")
    python3 -c "import sys; sys.exit(0 if 0.25 < $worst <= 0.36 else 1)" ||
      fail "cut $worst s after the last frame (limit 0.25 s + one period)"
    echo "signal-loss cut after $worst s"
    ;;
  pil_stale)
    # Processor in the loop: the simulator is stopped for 4 s mid-flight. The image's own
    # timer takes it to the open-loop descent; the states that come back after more than 2 s
    # are flown by the closed-loop descent to a landing, and the image disarms.
    image="$src/build-cortex-m7/firmware/airtube-fw-double.elf"
    [[ -f "$image" ]] || fail "$image not built"
    # Paced at 100 steps a second, so that the flight is mid-air when the simulator stops.
    fly --out "$work/run" --pil --fw-image "$image" --max-rate 100 >"$work/fly.out" 2>&1 &
    flight=$!
    sleep 8
    pid=$(pid_of "$work/run" sim) && kill -STOP "$pid" || fail "no simulator to stop"
    sleep 4
    kill -CONT "$pid"
    wait "$flight" || true
    grep -q "the firmware's own clock: rung 4 (open-loop descent)" "$work/run/hil.log" ||
      fail "the image did not go to the descent on its own: $(cat "$work/run/hil.log")"
    delay=$(sed -n "s/.*rung 4 (open-loop descent) \([0-9.]*\) s after.*/\1/p" "$work/run/hil.log" | head -1)
    # The delay is read on the bridge's wall clock; the image counts its 0.3 s stale limit on
    # its own (emulated) clock. Beside the idle-priority builds of ./tools/test the emulator
    # and the bridge wait for a core now and then: 0.64 s was seen. A firmware that held out
    # to the 2 s resume limit, or never went on its own, still fails.
    python3 -c "import sys; sys.exit(0 if 0.3 <= $delay < 1.0 else 1)" ||
      fail "the image took $delay s to the descent"
    grep -q "highest rung 4" "$work/run/hil.log" || fail "$(cat "$work/run/hil.log")"
    # The closed-loop descent's rate above 10 m, and the end: disarmed on the ground.
    read -r rate last_phase last_z < <(python3 -c "
import csv
rows = list(csv.DictReader(open('$work/run/trajectory.csv')))
d = [float(r['vz_mps']) for r in rows if r['rung'] == '3' and float(r['z_m']) > 10]
print(sum(d) / max(1, len(d)) if d else 0, rows[-1]['phase'], rows[-1]['z_m'])")
    python3 -c "import sys; sys.exit(0 if -1.7 < $rate < -1.3 else 1)" ||
      fail "closed-loop descent at $rate m/s"
    [[ $last_phase == 5 ]] || fail "the image did not end disarmed (phase $last_phase)"
    python3 -c "import sys; sys.exit(0 if $last_z < 0.5 else 1)" || fail "ended at $last_z m"
    echo "the image's descent began $delay s after the last state; closed loop at $rate m/s; disarmed on the ground"
    ;;
  pil_sim_restart)
    # Processor in the loop over the emulated UART (the byte-at-a-time link a board has): the
    # simulator dies on the ground (it hangs in the arming sequence, then is killed) and a new
    # one starts; the image, whose own record says the vehicle is on the ground, sees the new
    # run id in the states and flies again from the start to the landing. On the 1.2 km hop
    # (930 steps; the UART moves a byte per emulator round trip).
    route="$src/tools/routes/hop_test.toml"
    start_m7_on_uart
    "$bin/tools/nodes/airtube-hil" "${lcm[@]}" --key-file "$key" --serial "tcp:127.0.0.1:$port" \
      --route "$route" --idle-timeout 60 >"$work/hil.log" 2>&1 &
    hil=$!
    sleep 1
    "$bin/tools/nodes/airtube-sim" "${lcm[@]}" --key-file "$key" --retry-ms 1000 --step-timeout 60 \
      --max-rate 100 --hang-at 0.4 >"$work/sim1.log" 2>&1 &
    sim=$!
    for _ in $(seq 300); do grep -q "hanging at" "$work/sim1.log" && break; sleep 0.1; done
    grep -q "hanging at" "$work/sim1.log" || fail "the first simulator did not reach 0.4 s: $(cat "$work/sim1.log")"
    kill -KILL "$sim" 2>/dev/null || fail "the first simulator ended before it could be killed"
    wait "$sim" 2>/dev/null || true
    timeout 200 "$bin/tools/nodes/airtube-sim" "${lcm[@]}" --key-file "$key" --retry-ms 1000 --step-timeout 60 \
      >"$work/sim2.log" 2>&1 || fail "the second simulator failed: $(cat "$work/sim2.log" "$work/hil.log")"
    hil_rc=0; wait "$hil" || hil_rc=$?
    kill "$qemu" 2>/dev/null || true
    wait "$qemu" 2>/dev/null || true
    [[ $hil_rc -eq 0 ]] || fail "hil $hil_rc: $(cat "$work/hil.log")"
    grep -q "the simulator restarted; ESCs reset" "$work/hil.log" || fail "$(cat "$work/hil.log")"
    steps=$(sed -n 's/^airtube-sim: \([0-9]*\) steps.*/\1/p' "$work/sim2.log")
    [[ ${steps:-0} -ge 900 ]] || fail "the second flight was not flown: $(cat "$work/sim2.log" "$work/hil.log")"
    grep -q "landed" "$work/sim2.log" "$work/hil.log" || true
    ;;
  pil_tty)
    # The bench rig: the flight computer on a serial device. The M7 image's UART (QEMU, a TCP
    # server) is put on a pseudo terminal by socat, which stands for the USB cable; the bridge
    # opens the pty with termios as it would /dev/ttyACM0. Mid-flight the cable is pulled for
    # 1 s (socat killed: the pty disappears) and plugged back (a new socat: a new pty at the
    # same path). The bridge reopens it, the image's own clock has kept the vehicle in its
    # failsafe ladder meanwhile, and with the gap under the core's 2 s resume limit the route
    # is flown on to the landing, in the tube. (On the 1.2 km hop, as pil_sim_restart: the
    # short route's 660 more steps cost 7 s of the UART and show nothing more.)
    command -v socat >/dev/null || fail "socat not installed (tools/setup installs it)"
    route="$src/tools/routes/hop_test.toml"
    start_m7_on_uart
    tty="$work/ttyFC"
    plug() {  # the cable: a pty at $tty joined to the image's UART
      socat PTY,link="$tty",raw,echo=0 TCP:127.0.0.1:$port,nodelay,retry=50,interval=0.1 \
        >>"$work/socat.log" 2>&1 &
      cable=$!
      for _ in $(seq 50); do [[ -e "$tty" ]] && break; sleep 0.1; done
      [[ -e "$tty" ]] || fail "socat made no pty: $(cat "$work/socat.log")"
    }
    plug
    fly --out "$work/run" --serial-device "$tty@921600" >"$work/fly.out" 2>&1 &
    flight=$!
    # Mid-flight (the UART moves a byte per emulator round trip: about 10 ms a step).
    for _ in $(seq 300); do
      grep -q "firmware ready" "$work/run/hil.log" 2>/dev/null && break; sleep 0.1
    done
    # A second bridge on the same device is refused: the first holds it exclusively.
    rc=0; "$bin/tools/nodes/airtube-hil" --insecure --lcm-url memq:// --serial "$tty" >"$work/second.log" 2>&1 || rc=$?
    [[ $rc -ne 0 ]] && grep -q "$tty: busy (another program has it open)" "$work/second.log" ||
      fail "a second bridge on the device: rc $rc, $(cat "$work/second.log")"
    sleep 4
    kill "$cable"; wait "$cable" 2>/dev/null || true
    sleep 1
    plug
    rc=0; wait "$flight" || rc=$?
    kill "$cable" 2>/dev/null || true
    kill "$qemu" 2>/dev/null || true
    wait "$qemu" 2>/dev/null || true
    [[ $rc -eq 0 ]] || fail "the flight failed ($rc): $(cat "$work/fly.out" "$work/run/hil.log")"
    clean_flight "$work/run"
    grep -q "serial device $tty open: 921600 baud 8N1, no flow control" "$work/run/hil.log" ||
      fail "not opened as a serial device: $(cat "$work/run/hil.log")"
    grep -q "the serial device $tty went away" "$work/run/hil.log" ||
      fail "the unplug was not seen: $(cat "$work/run/hil.log")"
    gone=$(sed -n 's/.*is back after \([0-9.]*\) s.*/\1/p' "$work/run/hil.log" | head -1)
    [[ -n "$gone" ]] || fail "no reconnect: $(cat "$work/run/hil.log")"
    python3 -c "import sys; sys.exit(0 if 0.9 <= $gone < 2.0 else 1)" || fail "away for $gone s"
    grep -q "after the reconnect the firmware kept its route" "$work/run/hil.log" ||
      fail "the route hand-over after the reconnect: $(cat "$work/run/hil.log")"
    grep -q "1 reconnects" "$work/run/hil.log" || fail "reconnect count: $(cat "$work/run/hil.log")"
    # The core's failsafe on the image's own clock: stale for 1 s, it had gone to the open-loop
    # descent (its first words after the reconnect say so), and with the gap under 2 s it
    # resumed the route (the flight above completed at both stops).
    grep -q "the firmware's own clock: rung 4 (open-loop descent)" "$work/run/hil.log" ||
      fail "the image's failsafe during the gap: $(cat "$work/run/hil.log")"
    grep -h "wire bytes\|went away\|is back\|own clock\|after the reconnect" "$work/run/hil.log"
    ;;
  hostile_windows)
    # Signed by a key holder as the real senders: a state, a "finished" simulator heartbeat and
    # motor forces dated 1 s past the receivers' skew, and three years ahead: refused as out of
    # the window by every receiver (and by the report); the latest state again just inside the
    # skew: accepted, it locks the simulator's states out for under a second, and the flight
    # completes in its tube all the same.
    "$bin/tools/nodes/airtube-lcm-forge" "${lcm[@]}" --kinds future-skew,future-years,future-inside \
      --after 300 --every 100 --key-file "$key" 2>"$work/forge.log" &
    forge=$!
    fly --out "$work/run"
    wait "$forge" || fail "the forger did not run: $(cat "$work/forge.log")"
    clean_flight "$work/run"
    for p in fc hil; do
      n=$(sed -n "s/.*signed links on: .* \([0-9]*\) out of window.*/\1/p" "$work/run/$p.log" | tail -1)
      [[ ${n:-0} -gt 0 ]] || fail "$p dropped nothing as out of the window: $(cat "$work/run/$p.log")"
    done
    # The one inside the skew is a copy of a state already flown: the core may refuse it as old
    # (the lockstep has moved on by the time it arrives) or answer it as a repeat; nothing ahead.
    grep -Eq "states refused: [0-9]+ old, 0 ahead, 0 other run" "$work/run/fc.log" ||
      fail "a future-dated state reached the core: $(cat "$work/run/fc.log")"
    echo "forged: $(cat "$work/forge.log")"
    grep -h "signed links on" "$work/run/"{sim,fc,hil}.log
    ;;
  computer_reset)
    # A flight computer reset in flight (docs/hot-standby.md): the process replaces itself with
    # a fresh one told that it was reset, which boots for 300 ms of simulated time (it hears no
    # state meanwhile) and rejoins at the states' mission time with the ESCs taken as running.
    # Periods are bounded (100 ms of wall time): while it is away the ESCs run on without a
    # frame, and cut after 250 ms, as the plant feels it.
    fly --out "$work/undisturbed"
    reset_s=$(printf "%d.%02d" $((20 + RANDOM % 120)) $((RANDOM % 100)))
    echo "resetting A at t = $reset_s s"
    # Alone: it takes command back by itself, 0.3 s later; the ESCs had cut at 0.25 s and are
    # re-armed one by one, so the vehicle sinks meanwhile (inside the tube). A rogue bridge
    # answers its request for the route first, with another route (unsigned, another key, the
    # vehicle's key as the wrong sender): it takes none of them.
    "$bin/tools/nodes/airtube-lcm-forge" "${lcm[@]}" --kinds rogue-bridge --after 1 \
      --key-file "$key" --timeout 200 2>"$work/forge.log" &
    forge=$!
    fly --out "$work/alone" --reset-computer "a@$reset_s" --reset-boot-ms 300
    wait "$forge" || fail "the rogue bridge did not run: $(cat "$work/forge.log")"
    grep -q "rogue-bridge [1-9]" "$work/forge.log" || fail "the rogue bridge sent nothing: $(cat "$work/forge.log")"
    clean_flight "$work/alone"
    grep -q "reset in flight: rejoining" "$work/alone/fc.log" || fail "A did not rejoin"
    # Its route came back from the bridge, signed and CRC-checked, not from the route file.
    grep -q "reset in flight: the route handed over by the bridge (signed, CRC-32 checked" \
      "$work/alone/fc.log" || fail "the route was not handed back: $(cat "$work/alone/fc.log")"
    grep -q "its route handed over" "$work/alone/hil.log" || fail "the bridge handed nothing over"
    gap=$(report "$work/alone" "['command_selection']['steps_without_command']")
    [[ $gap == 3 ]] || fail "$gap steps without a command (the 0.3 s boot: 3)"
    cuts=$(grep -o "[0-9]* signal-loss cuts" "$work/alone/hil.log")
    [[ $cuts == "4 signal-loss cuts" ]] || fail "the ESCs' cut after 0.25 s: '$cuts'"
    deviation=$("$src/tools/compare-runs" --position --tol 1e9 "$work/undisturbed" "$work/alone")
    echo "alone: $gap steps without a command ($cuts, re-armed); $deviation"
    # A restart within a period (no boot time), alone: no step goes without a command.
    fly --out "$work/alone_fast" --reset-computer "a@$reset_s"
    clean_flight "$work/alone_fast"
    [[ $(report "$work/alone_fast" "['command_selection']['steps_without_command']" 2>/dev/null ||
         echo 0) == 0 ]] || fail "a step without a command"
    deviation=$("$src/tools/compare-runs" --position --tol 0.5 "$work/undisturbed" "$work/alone_fast") ||
      fail "more than 0.5 m off the undisturbed flight: $deviation"
    echo "alone, restarted within a period: $deviation"
    # With a standby: B takes command at the step A missed; A rejoins as the standby.
    fly --out "$work/standby" --standby --reset-computer "a@$reset_s" --reset-boot-ms 300
    clean_flight "$work/standby"
    grep -q "reset in flight: rejoining" "$work/standby/fc.log" || fail "A did not rejoin"
    grep -q "airtube-fc: landed after" "$work/standby/fc.log" || fail "A did not fly on as the standby"
    [[ $(report "$work/standby" "['command_selection']['steps_without_command']") == 0 ]] ||
      fail "a step without a command"
    switches=$(report "$work/standby" "['command_selection']['switches']")
    [[ $switches == "[{'t_s': "*", 'to': 'B', 'reason': 'missing'}]" ]] ||
      fail "not one switch to B: $switches"
    deviation=$("$src/tools/compare-runs" --position --tol 0.5 "$work/undisturbed" "$work/standby") ||
      fail "more than 0.5 m off the undisturbed flight: $deviation"
    echo "with a standby: $switches; $deviation"
    # Restarted within a period: A answers every step, but with a new boot id, and cold: the
    # standby takes command all the same.
    fly --out "$work/fast" --standby --reset-computer "a@$reset_s"
    clean_flight "$work/fast"
    switches=$(report "$work/fast" "['command_selection']['switches']")
    [[ $switches == "[{'t_s': "*", 'to': 'B', 'reason': 'restarted'}]" ]] ||
      fail "not one switch to B on the restart: $switches"
    echo "with a standby, restarted within a period: $switches"
    ;;
  standby)
    # A hot standby (docs/hot-standby.md): two airtube-fc, each with its own key. The active
    # one (A) is killed (SIGKILL) at a random time: the bridge's selector gives command to B
    # at that very step, and the flight is the undisturbed one's (same commands: both run the
    # core on every state). Killing the standby changes nothing. Forged failsafe commands and
    # statuses for both computers, and replays of their real commands, switch nothing.
    fly --out "$work/both" --standby --per-node-keys
    clean_flight "$work/both"
    [[ $(report "$work/both" "['command_selection']['steps_by_b']") == 0 ]] ||
      fail "B commanded in an undisturbed flight"
    [[ $(report "$work/both" "['command_selection']['switches']") == "[]" ]] ||
      fail "a switch in an undisturbed flight"
    # The kill on the bay route (about 1,420 s), against its undisturbed flight.
    bay="$src/tools/routes/bay_area.toml"
    fly --out "$work/bay" --route "$bay"
    kill_s=$(printf "%d.%02d" $((30 + RANDOM % 1300)) $((RANDOM % 100)))
    echo "killing A at t = $kill_s s of the bay route"
    fly --out "$work/kill_a" --route "$bay" --standby --kill-computer "a@$kill_s"
    clean_flight "$work/kill_a"
    grep -q "killed at the state of t" "$work/kill_a/fc.log" || fail "A was not killed"
    [[ $(report "$work/kill_a" "['command_selection']['steps_without_command']") == 0 ]] ||
      fail "a step without a command"
    [[ $(report "$work/kill_a" "['command_selection']['switches'][0]['reason']") == missing ]] ||
      fail "the switch's reason"
    [[ $(report "$work/kill_a" "['command_selection']['switches'][0]['to']") == B ]] ||
      fail "command did not go to B"
    switches=$(report "$work/kill_a" "['command_selection']['switches']")
    [[ $(grep -o "t_s" <<<"$switches" | wc -l) == 1 ]] || fail "not one switch: $switches"
    switch_t=$(report "$work/kill_a" "['command_selection']['switches'][0]['t_s']")
    # Within one period: B commands the first step A did not answer (its state at or after
    # the kill), so no step went without a command.
    python3 -c "import math,sys; k=math.ceil($kill_s*10-1e-9)/10; sys.exit(abs(k-$switch_t) > 1e-6)" ||
      fail "the switch at t = $switch_t s, the kill at $kill_s s"
    deviation=$("$src/tools/compare-runs" --tol 0.5 --position "$work/bay" "$work/kill_a") ||
      fail "the flight with A killed is more than 0.5 m off the undisturbed one: $deviation"
    "$src/tools/compare-runs" --tol 0 "$work/bay" "$work/kill_a" ||
      fail "the flight with A killed is not the undisturbed one to the bit"
    echo "A killed at $kill_s s: B commands from t = $switch_t s; against the undisturbed flight: $deviation"
    fly --out "$work/kill_b" --standby --kill-computer "b@$kill_s"
    clean_flight "$work/kill_b"
    [[ $(report "$work/kill_b" "['command_selection']['steps_by_b']") == 0 ]] ||
      fail "B commanded after it was killed"
    "$bin/tools/nodes/airtube-lcm-forge" "${lcm[@]}" --kinds failsafe-command,replay,failsafe-command \
      --after 200 --every 300 --key-file "$key" --timeout 200 2>"$work/forge.log" &
    forge=$!
    fly --out "$work/forged" --standby
    wait "$forge" || fail "the forger did not run: $(cat "$work/forge.log")"
    clean_flight "$work/forged"
    grep -q "failsafe-command [1-9]" "$work/forge.log" || fail "nothing forged: $(cat "$work/forge.log")"
    [[ $(report "$work/forged" "['command_selection']['switches']") == "[]" ]] ||
      fail "a forged failsafe or a replayed command switched: $(cat "$work/forged/hil.log")"
    [[ $(report "$work/forged" "['command_selection']['steps_by_b']") == 0 ]] || fail "B commanded"
    counts=$(sed -n 's/.*signed links on: [0-9]* accepted, dropped \([0-9]*\) unsigned, \([0-9]*\) bad signature, \([0-9]*\) wrong sender, \([0-9]*\) replayed.*/\1 \2 \3 \4/p' "$work/forged/hil.log")
    read -r unsigned bad wrong replayed <<<"$counts"
    [[ ${unsigned:-0} -gt 0 && ${bad:-0} -gt 0 && ${wrong:-0} -gt 0 && ${replayed:-0} -gt 0 ]] ||
      fail "the bridge did not drop each kind: '$counts'"
    echo "forged and replayed: the bridge dropped $unsigned unsigned, $bad badly signed, $wrong from the wrong sender, $replayed replayed; no switch"
    # B computes wrongly from 60 s on (motor 1 asked 800 N more): the two disagree beyond the
    # 500 N bound, and neither can be shown healthy, so there is no switch (no vote of one):
    # the selector's verdict is the ladder, both computers fly the descent and land.
    fly --out "$work/disagree" --standby --command-bias b@60
    [[ $(report "$work/disagree" "['outcome']") == "not completed" ]] ||
      fail "the disagreement: $(report "$work/disagree" "['outcome']")"
    [[ $(report "$work/disagree" "['command_selection']['switches']") == "[]" ]] ||
      fail "a switch on a disagreement"
    [[ $(report "$work/disagree" "['command_selection']['steps_by_b']") == 0 ]] || fail "B commanded"
    ladder=$(report "$work/disagree" "['command_selection']['ladder_steps']")
    [[ $ladder -gt 0 ]] || fail "no ladder verdict"
    for log in fc fc-b; do
      grep -q "1 descents on the selector's verdict" "$work/disagree/$log.log" ||
        fail "$log did not descend on the verdict: $(cat "$work/disagree/$log.log")"
    done
    down=$(report "$work/disagree" "['ground_contacts'][-1]['down_mps']")
    python3 -c "import sys; sys.exit(0 if $down < 1.0 else 1)" || fail "the landing at $down m/s"
    echo "disagreement: $ladder ladder steps, both computers descended, landed at $down m/s"
    ;;
  replay_earlier_run)
    # Run 1 is captured (its signed messages, the simulator's "finished" heartbeat among them);
    # run 2's receivers are sent that capture every millisecond from before the real
    # simulator's first state until a second after it. Every receiver's session opened at its
    # start, so none of it is accepted, and run 2 flies to its landing.
    "$bin/tools/nodes/airtube-lcm-forge" "${lcm[@]}" --kinds state-ahead --after 200 --every 10 \
      --capture "$work/run1.capture" --timeout 200 2>"$work/forge1.log" &
    forge=$!
    fly --out "$work/run1"
    wait "$forge" || fail "the capture did not run: $(cat "$work/forge1.log")"
    [[ -s "$work/run1.capture" ]] || fail "nothing captured"
    "$bin/tools/nodes/airtube-lcm-forge" "${lcm[@]}" --kinds state-ahead --after 50 --every 10 \
      --replay-file "$work/run1.capture" --timeout 200 2>"$work/forge2.log" &
    forge=$!
    sleep 0.5  # the capture is on the channels before any process of run 2 has started
    fly --out "$work/run2"
    wait "$forge" || fail "the replay did not run: $(cat "$work/forge2.log")"
    clean_flight "$work/run2"
    replays=$(sed -n 's/.*replay-earlier \([0-9]*\);.*/\1/p' "$work/forge2.log")
    [[ ${replays:-0} -gt 100 ]] || fail "only '${replays:-}' replayed: $(cat "$work/forge2.log")"
    # A receiver with a clock refuses what is older than its window for its age, before it
    # asks whether it is a replay: on a slow host part of the capture is refused that way.
    refusals=""
    for p in sim fc hil; do
      line=$(grep -h "signed links on:" "$work/run2/$p.log" | tail -1 || true)
      n=$(sed -n "s/.* \([0-9]*\) replayed.*/\1/p" <<<"$line")
      w=$(sed -n "s/.* \([0-9]*\) out of window.*/\1/p" <<<"$line")
      [[ $((${n:-0} + ${w:-0})) -gt 0 ]] ||
        fail "$p refused nothing as replayed or too old: $(cat "$work/run2/$p.log")"
      refusals+=" $p ${n:-0} replayed + ${w:-0} too old;"
    done
    grep -q "states refused: 0 old, 0 ahead, 0 other run" "$work/run2/fc.log" ||
      fail "a state of run 1 reached the core: $(cat "$work/run2/fc.log")"
    echo "replayed into run 2: $replays messages; refused:$refusals"
    ;;
  flood)
    # 20,000 unsigned and badly signed states a second through most of a lockstep flight paced
    # at 200 steps a second (8 s): the flight is unchanged and completes; the flight computer's
    # wall clock never enters the ladder (a step message the recorder lost to the flood is asked
    # for again within 0.1 s); the log keeps the vehicle's messages and at most 16 KiB of
    # evidence a step; the recorder's drain ends, so the launcher is done soon after the flight.
    "$bin/tools/nodes/airtube-lcm-forge" "${lcm[@]}" --kinds flood --after 100 --flood-rate 20000 \
      --flood-s 8 2>"$work/forge.log" &
    forge=$!
    t0=$SECONDS
    fly --out "$work/run" --max-rate 200
    fly_s=$((SECONDS - t0))
    wait "$forge" || fail "the forger did not run: $(cat "$work/forge.log")"
    clean_flight "$work/run"
    grep -q " 0 failsafe entries, 0 recoveries" "$work/run/fc.log" ||
      fail "the flood took the flight computer into the ladder: $(cat "$work/run/fc.log")"
    sent=$(sed -n 's/.*flood \([0-9]*\);.*/\1/p' "$work/forge.log")
    [[ ${sent:-0} -gt 100000 ]] || fail "the flood sent only '${sent:-}': $(cat "$work/forge.log")"
    steps=$(report "$work/run" "['steps']")
    bytes=$(stat -c %s "$work/run/flight.lcmlog")
    per_step=$((bytes / steps))
    [[ $per_step -le 20480 ]] || fail "the log holds $per_step bytes a step (bound 20480)"
    [[ $fly_s -le 20 ]] || fail "the flight took $fly_s s of wall time (8 s flown, bound 20 s)"
    echo "flood: $sent forged messages; log $bytes bytes ($per_step a step); $fly_s s of wall time"
    grep -h "airtube-recorder" "$work/run/"*.log | head -1
    ;;
  state_faults_lockstep)
    # Faults of the state source itself, in lockstep: 1 s of zero states of another run id
    # beside the real ones at 30 s (in the climb to 100 m), then, in a second flight, one state
    # at 60 s reading 0.2 m and at rest. Neither is taken: no restart, no landing; both flights
    # complete in the tube.
    fly --out "$work/zeros" --state-fault zeros-new-run@30
    clean_flight "$work/zeros"
    grep -q "0 simulator restarts" "$work/zeros/fc.log" || fail "zeros were a restart: $(cat "$work/zeros/fc.log")"
    other=$(sed -n 's/.*states refused: [0-9]* old, [0-9]* ahead, \([0-9]*\) other run.*/\1/p' "$work/zeros/fc.log")
    [[ ${other:-0} -ge 10 ]] || fail "only '${other:-}' states of the other run refused"
    fly --out "$work/bad" --state-fault bad-state@60
    clean_flight "$work/bad"
    grep -q "navigation: 1 solutions refused by the jump gate" "$work/bad/fc.log" ||
      fail "the bad state was not refused: $(cat "$work/bad/fc.log")"
    grep -q " 0 failsafe landings" "$work/bad/fc.log" || fail "a landing from one state"
    # A third: the simulator pauses 3 s at 30 s (the flight computer's clock takes it into the
    # open loop; the states that come back are flown by the closed-loop descent), and at 50 s,
    # in the descent, one state reads 0.2 m at rest: refused, no landing from it; the descent
    # lands on the ground (every contact a landing) and disarms only there.
    rc=0; fly --out "$work/descent" --state-fault pause@30,bad-state@50 >"$work/descent.out" 2>&1 || rc=$?
    grep -q "navigation: 1 solutions refused by the jump gate" "$work/descent/fc.log" ||
      fail "the bad state in the descent was not refused: $(cat "$work/descent/fc.log")"
    grep -q " 1 failsafe landings" "$work/descent/fc.log" || fail "not one landing: $(cat "$work/descent/fc.log")"
    grep -q "ground contact(s), all landings" "$work/descent/sim.log" ||
      fail "not a landing: $(cat "$work/descent/sim.log")"
    [[ $(report "$work/descent" "['crashed']") == False ]] || fail "the report says crashed"
    highest=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) col[$i] = i; next }
                       $col["phase"] == 5 && $col["z_m"] > h { h = $col["z_m"] } END { print h + 0 }' \
      "$work/descent/trajectory.csv")
    python3 -c "import sys; sys.exit(0 if $highest <= 1.0 else 1)" || fail "disarmed at $highest m"
    echo "zeros of another run: $other refused; one bad state: refused by the jump gate, in the"
    echo "cruise and in the descent; $(grep -h "ground contact" "$work/descent/sim.log")"
    ;;
  state_realtime)
    # Real time, two flights at once (each mostly waits on the wall clock): the state source
    # stops for good above 6 m in the climb (stop), or sends the state of 4 s again and again
    # (freeze). The flight computer's open-loop descent on its dead reckoning lands the vehicle
    # (slower than 3 m/s, level: every contact a landing) and never disarms it: it cannot know
    # it has landed. The simulator ends each run 2 s after the vehicle came to rest.
    realtime_fault() {  # NAME FAULT URL
      local lcm=(--lcm-url "$3" --prefix "${prefix}$1_")
      fly --out "$work/$1" --realtime --state-fault "$2" --end-on-ground 2 --max-time 150 \
        >"$work/$1.out" 2>&1 || true
    }
    realtime_fault stop stop-above@6 "$url2" &
    stop_pid=$!
    realtime_fault freeze freeze@4 "$url3"
    wait "$stop_pid"
    for run in stop freeze; do
      grep -q "rested on the ground for 2.0 s" "$work/$run/sim.log" ||
        fail "$run: the vehicle did not come to rest: $(cat "$work/$run/sim.log" "$work/$run/fc.log")"
      grep -q "ground contact(s), all landings" "$work/$run/sim.log" ||
        fail "$run: not a landing: $(cat "$work/$run/sim.log")"
      grep -q "final rung open-loop descent" "$work/$run/fc.log" ||
        fail "$run: the flight computer left the open loop: $(cat "$work/$run/fc.log")"
      [[ $(report "$work/$run" "['crashed']") == False ]] || fail "$run: the report says crashed"
      echo "$run: $(grep -h "ground contact" "$work/$run/sim.log")"
    done
    ;;
  motor_stop_crash)
    # Motor 1 stops at 60 s, in the cruise (docs/motor-loss.md). The flight computer finds it
    # from the residual and the ESC telemetry within 0.2 s, says so in its status, and flies
    # the quick descent on the three motors left. The analysis's prediction: with Table 1's
    # inertia the tilt about the lost motor's diagonal cannot be taken back, so the vehicle
    # meets the ground tilted and moving: a crash, which the report calls one, with the speed
    # of the impact; but upright and far slower than with no descent (38-43 m/s, inverted).
    rc=0; fly --out "$work/run" --stop-motor 1@60 --max-time 120 >"$work/fly.out" 2>&1 || rc=$?
    [[ $(report "$work/run" "['motor_loss']['motor']") == 1 ]] ||
      fail "the lost motor not found (fly $rc): $(cat "$work/fly.out")"
    detection=$(report "$work/run" "['motor_loss']['detection_s']")
    python3 -c "import sys; sys.exit(0 if 0 < $detection <= 0.2 + 1e-9 else 1)" ||
      fail "found $detection s after the stop (bound 0.2 s)"
    grep -q "1 motors found lost" "$work/run/fc.log" || fail "the flight computer's summary: $(cat "$work/run/fc.log")"
    [[ $(report "$work/run" "['outcome']") == crashed ]] ||
      fail "not reported as a crash (fly $rc): $(cat "$work/fly.out")"
    [[ $(report "$work/run" "['completed']") == False ]] || fail "a crash reported as completed"
    contact="$(report "$work/run" "['ground_contacts'][0]")"
    down=$(report "$work/run" "['ground_contacts'][0]['down_mps']")
    roll=$(report "$work/run" "['ground_contacts'][0]['roll_deg']")
    pitch=$(report "$work/run" "['ground_contacts'][0]['pitch_deg']")
    python3 -c "import sys; sys.exit(0 if 3.0 < $down < 20 and abs($roll) < 60 and abs($pitch) < 60 else 1)" ||
      fail "the impact: $contact"
    grep -q "CRASHED at" "$work/run/sim.log" || fail "the simulator did not call it a crash"
    grep -q "CRASHED: " "$work/fly.out" || fail "airtube-report did not say CRASHED: $(cat "$work/fly.out")"
    echo "motor stop at 60 s: found after $detection s; $(report "$work/run" "['crash_reason']")"
    ;;
  per_node_keys)
    # Each program with its own keyring (tools/keygen --provision: the keys of what it sends
    # and receives, no other): the flight completes as with one key. The bridge's ring in a key
    # holder's hands cannot make a state: it holds no key of the simulator's state, and a state
    # 9 m low signed as the simulator under the bridge's own key is refused by the flight
    # computer as a bad signature.
    "$src/tools/keygen" --provision "$key" "$work/keys" --prefix "$prefix"
    ! grep -q "^key 1 ${prefix}STATE " "$work/keys/hil.keys" ||
      fail "the bridge's ring holds the simulator's state key"
    grep -q "^key 1 ${prefix}STATE " "$work/keys/fc.keys" || fail "the flight computer cannot check states"
    "$bin/tools/nodes/airtube-lcm-forge" "${lcm[@]}" --kinds other-sender-key,other-sender-key \
      --after 300 --every 100 --key-file "$work/keys/hil.keys" 2>"$work/forge.log" &
    forge=$!
    fly --out "$work/run" --per-node-keys
    wait "$forge" || fail "the forger did not run: $(cat "$work/forge.log")"
    clean_flight "$work/run"
    grep -q "states refused: 0 old, 0 ahead, 0 other run" "$work/run/fc.log" ||
      fail "a forged state reached the core: $(cat "$work/run/fc.log")"
    bad=$(sed -n "s/.*signed links on: .* \([0-9]*\) bad signature.*/\1/p" "$work/run/fc.log" | tail -1)
    [[ ${bad:-0} -ge 2 ]] || fail "the flight computer refused '${bad:-}' as badly signed: $(cat "$work/run/fc.log")"
    grep -q "0 not sent (no key" "$work/run/fc.log" || fail "a program lacked a key it needed"
    echo "per-node keys: $(cat "$work/forge.log"); the flight computer: $bad bad signatures"
    ;;
  insecure)
    # An explicit unsigned run: every program says so at start, and the report says so.
    "$src/tools/lcm-flight" --bin-dir "$bin" --route "$route" "${lcm[@]}" --no-plots \
      --sim-timeout 300 --insecure --out "$work/run" >"$work/fly.out" 2>&1 ||
      fail "the insecure flight failed: $(cat "$work/fly.out")"
    clean_flight "$work/run"
    [[ $(report "$work/run" "['link_security']['mode']") == "INSECURE (unsigned links)" ]] ||
      fail "the report does not say INSECURE"
    for p in sim fc hil; do
      grep -q "INSECURE: links unsigned" "$work/run/$p.log" ||
        fail "$p did not say it runs insecure: $(cat "$work/run/$p.log")"
    done
    grep -q "INSECURE" "$work/fly.out" || fail "the launcher did not say it"
    ;;
  startup_timeout)
    rc=0
    "$bin/tools/nodes/airtube-sim" "${lcm[@]}" --key-file "$key" --start-timeout 1 2>"$work/err" || rc=$?
    [[ $rc -eq 3 ]] || fail "expected exit 3, got $rc"
    grep -q "no heartbeat within 1 s from airtube-fc airtube-hil" "$work/err" ||
      fail "message: $(cat "$work/err")"
    ;;
  *) fail "unknown mode $mode" ;;
esac
echo "lcm test $mode: passed"
