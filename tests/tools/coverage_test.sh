#!/usr/bin/env bash
# tools/coverage's counting and its --min-branches check, without its build: one firmware file
# (firmware/src/esc/dshot.cpp) compiled with --coverage where the tool looks for the firmware's
# objects, run by a program that takes only some of its branches; the table names the file, and
# the check passes at a low bar and fails (exit 1, naming the folder) at 100 %.
# usage: coverage_test.sh SOURCE_DIR WORK_DIR
set -euo pipefail
src=$1
work=$2
rm -rf "$work"
fail() { echo "FAILED: $*" >&2; exit 1; }
objects="$work/build/firmware/CMakeFiles/airtube_firmware.dir/src/esc"
mkdir -p "$objects"
cat >"$work/main.cpp" <<'CPP'
#include "airtube/firmware/esc/dshot.hpp"
int main() {
  const airtube::esc::ThrustCurve curve;
  return curve.forceAt(1000) > 0 ? 0 : 1;  // throttleFor's branches are left untaken
}
CPP
g++ -std=c++17 -O0 --coverage -I"$src/firmware/include" -c "$src/firmware/src/esc/dshot.cpp" \
  -o "$objects/dshot.cpp.o"
g++ -std=c++17 -O0 -I"$src/firmware/include" -c "$work/main.cpp" -o "$work/main.o"
g++ --coverage "$objects/dshot.cpp.o" "$work/main.o" -o "$work/program"
"$work/program" || fail "the program failed"
"$src/tools/coverage" --no-build --build-dir "$work/build" --folders firmware/src/esc \
  --min-branches 10 >"$work/low.out" 2>&1 || fail "a 10 % bar failed: $(cat "$work/low.out")"
grep -Eq "^firmware/src/esc/dshot.cpp +[0-9]+ +[0-9]+ " "$work/low.out" ||
  fail "the file is not in the table: $(cat "$work/low.out")"
rc=0
"$src/tools/coverage" --no-build --build-dir "$work/build" --folders firmware/src/esc \
  --min-branches 100 >"$work/high.out" 2>&1 || rc=$?
[[ $rc == 1 ]] || fail "a 100 % bar: exit $rc, not 1: $(cat "$work/high.out")"
grep -q "coverage: firmware/src/esc: .* % of branches, below 100 %" "$work/high.out" ||
  fail "the folder below the bar is not named: $(cat "$work/high.out")"
# --uncovered lists the untaken lines; --require-reasons passes when each has its reason, and
# fails on one without (naming it) and on a reason that matches no untaken line (stale).
"$src/tools/coverage" --no-build --build-dir "$work/build" --folders firmware/src/esc \
  --uncovered --reasons /dev/null >"$work/lines.out" 2>&1 || fail "--uncovered: $(cat "$work/lines.out")"
grep -Eq "^firmware/src/esc/dshot.cpp:[0-9]+: [0-9]+ of [0-9]+ not taken: .*\[NO REASON\]$" "$work/lines.out" ||
  fail "no untaken line listed: $(cat "$work/lines.out")"
reasons() {  # FILE LINE_TEXT...: a reasons file with one entry a text
  local out=$1
  shift
  : >"$out"
  for text in "$@"; do
    printf '[[branch]]\nfile = "firmware/src/esc/dshot.cpp"\nline = "%s"\nreason = "planted"\n' \
      "$text" >>"$out"
  done
}
mapfile -t untaken < <(sed -n 's/^firmware\/src\/esc\/dshot.cpp:[0-9]*: [0-9]* of [0-9]* not taken: \(.*\)  \[NO REASON\]$/\1/p' "$work/lines.out")
[[ ${#untaken[@]} -ge 2 ]] || fail "fewer than two untaken lines: $(cat "$work/lines.out")"
reasons "$work/all.toml" "${untaken[@]}"
"$src/tools/coverage" --no-build --build-dir "$work/build" --folders firmware/src/esc \
  --require-reasons --reasons "$work/all.toml" >"$work/all.out" 2>&1 ||
  fail "every untaken line argued, yet it failed: $(cat "$work/all.out")"
reasons "$work/one-missing.toml" "${untaken[@]:1}"
rc=0
"$src/tools/coverage" --no-build --build-dir "$work/build" --folders firmware/src/esc \
  --require-reasons --reasons "$work/one-missing.toml" >"$work/missing.out" 2>&1 || rc=$?
[[ $rc == 1 ]] && grep -qF "no reason given: ${untaken[0]}" "$work/missing.out" ||
  fail "a line without its reason passed (exit $rc): $(cat "$work/missing.out")"
reasons "$work/stale.toml" "${untaken[@]}" "a line that is not in the file"
rc=0
"$src/tools/coverage" --no-build --build-dir "$work/build" --folders firmware/src/esc \
  --require-reasons --reasons "$work/stale.toml" >"$work/stale.out" 2>&1 || rc=$?
[[ $rc == 1 ]] && grep -q "stale reason" "$work/stale.out" ||
  fail "a stale reason passed (exit $rc): $(cat "$work/stale.out")"
echo "coverage: $(grep "^firmware/src/esc/dshot.cpp" "$work/low.out"); the bar's check fails below it; a line without its reason and a stale reason fail --require-reasons"
