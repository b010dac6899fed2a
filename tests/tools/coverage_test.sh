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
echo "coverage: $(grep "^firmware/src/esc/dshot.cpp" "$work/low.out"); the bar's check fails below it"
