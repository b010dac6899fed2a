#!/usr/bin/env bash
# The checks of the coding standard fail on planted defects, each with its file and line:
# - the compiler, with the firmware library's own flags (from the build's compile database): a
#   solve() whose result is ignored ([[nodiscard]] under -Werror) and a narrowing conversion
#   (-Wconversion);
# - tools/static-analysis --tidy: a function of 101 lines (readability-function-size) and an
#   unchecked fclose (cert-err33-c);
# - tools/static-analysis --cppcheck: a write past an array's end;
# - tools/static-analysis --format: a misformatted line.
# Each planted tree is checked once without its defect first, so that a check failing for
# another reason (a missing include, a tool that does not run) cannot pass as a catch.
#
# usage: static_analysis_test.sh SOURCE_DIR BUILD_DIR WORK_DIR
set -euo pipefail
src=$1
bin=$2
work=$3
rm -rf "$work"
mkdir -p "$work"
analysis="$src/tools/static-analysis"

fail() {
  echo "FAIL: $*" >&2
  exit 1
}
# expect_finding NAME OUTPUT PATTERN: the check's output names the planted defect.
expect_finding() {
  if ! grep -E -- "$3" "$2" >/dev/null; then
    cat "$2" >&2
    fail "$1: the planted defect was not reported as /$3/"
  fi
  echo "caught: $1: $(grep -E -m1 -- "$3" "$2")"
}

# --- the compiler with the firmware library's flags ------------------------------------------
firmware_command() {  # the compile command of a firmware unit, for another source file
  python3 - "$bin/compile_commands.json" "$1" <<'EOF'
import json, shlex, sys
database, source = sys.argv[1], sys.argv[2]
for entry in json.load(open(database)):
    if entry["file"].endswith("firmware/src/esc/dshot.cpp"):
        words = shlex.split(entry["command"])
        out, skip = [], False
        for w in words:
            if skip:
                skip = False
                continue
            if w in ("-o", "-c", "-MF", "-MT"):
                skip = True
                continue
            if w in ("-MD",) or w.endswith("dshot.cpp"):
                continue
            out.append(w)
        print(" ".join(shlex.quote(w) for w in out + ["-fsyntax-only", source]))
        break
else:
    sys.exit("no firmware unit in " + database)
EOF
}
compile_firmware() {  # compile_firmware SOURCE LOG: the exit code of the firmware's compiler
  local cmd
  cmd=$(firmware_command "$1")
  (cd "$bin" && eval "$cmd") >"$2" 2>&1
}

cat >"$work/ignored_solve.cpp" <<'EOF'
#include "airtube/firmware/solver/flight_solver.hpp"

namespace {
airtube::solver::FlightSolver<double> g_solver;
airtube::solver::FlightQp<double> g_qp;
}  // namespace

void plantedSolve() {
  static_cast<void>(g_solver.solve(g_qp, false));
}
EOF
compile_firmware "$work/ignored_solve.cpp" "$work/ignored_solve.clean.log" ||
  { cat "$work/ignored_solve.clean.log" >&2; fail "the solve with its result read does not compile"; }
sed -i 's/  static_cast<void>(g_solver.solve(g_qp, false));/  g_solver.solve(g_qp, false);/' \
  "$work/ignored_solve.cpp"
if compile_firmware "$work/ignored_solve.cpp" "$work/ignored_solve.log"; then
  fail "an ignored solve() result compiled with the firmware's flags"
fi
expect_finding "ignored solve() result" "$work/ignored_solve.log" \
  "ignored_solve\.cpp:9:[0-9]+: error: ignoring return value"

cat >"$work/narrowing.cpp" <<'EOF'
#include <cstdint>

std::uint8_t plantedNarrowing(int value) {
  return static_cast<std::uint8_t>(value);
}
EOF
compile_firmware "$work/narrowing.cpp" "$work/narrowing.clean.log" ||
  { cat "$work/narrowing.clean.log" >&2; fail "the explicit conversion does not compile"; }
sed -i 's/  return static_cast<std::uint8_t>(value);/  return value;/' "$work/narrowing.cpp"
if compile_firmware "$work/narrowing.cpp" "$work/narrowing.log"; then
  fail "a narrowing conversion compiled with the firmware's flags"
fi
expect_finding "narrowing conversion" "$work/narrowing.log" \
  "narrowing\.cpp:4:[0-9]+: error: conversion .*-Werror=conversion"

# --- clang-tidy ---------------------------------------------------------------------------------
tree="$work/tidy"
mkdir -p "$tree/firmware/src" "$tree/hil/src" "$tree/build"
cp "$src/.clang-tidy" "$tree/"
{
  echo "int plantedLong(int x) {"
  for i in $(seq 1 99); do echo "  x += $i;"; done
  echo "  return x;"
  echo "}"
} >"$tree/firmware/src/long_function.cpp"
cat >"$tree/hil/src/unchecked_close.cpp" <<'EOF'
#include <cstdio>

bool plantedClose(const char* path) {
  std::FILE* f = std::fopen(path, "w");
  if (f == nullptr) return false;
  return std::fclose(f) == 0;
}
EOF
cat >"$tree/build/compile_commands.json" <<EOF
[
  {"directory": "$tree/build", "file": "$tree/firmware/src/long_function.cpp",
   "command": "c++ -std=c++17 -c $tree/firmware/src/long_function.cpp"},
  {"directory": "$tree/build", "file": "$tree/hil/src/unchecked_close.cpp",
   "command": "c++ -std=c++17 -c $tree/hil/src/unchecked_close.cpp"}
]
EOF
# Without the defects: 97 lines of additions (100 with the signature and the end), the result
# of fclose read.
sed -i '/  x += 9[89];/d' "$tree/firmware/src/long_function.cpp"
"$analysis" --tidy --source-dir "$tree" --build-dir "$tree/build" >"$work/tidy.clean.log" 2>&1 ||
  { cat "$work/tidy.clean.log" >&2; fail "clang-tidy reports the tree without its defects"; }
sed -i 's/  x += 97;/  x += 97;\n  x += 98;\n  x += 99;/' "$tree/firmware/src/long_function.cpp"
sed -i 's/  return std::fclose(f) == 0;/  std::fclose(f);\n  return true;/' \
  "$tree/hil/src/unchecked_close.cpp"
if "$analysis" --tidy --source-dir "$tree" --build-dir "$tree/build" >"$work/tidy.log" 2>&1; then
  cat "$work/tidy.log" >&2
  fail "clang-tidy passed a 101-line function and an unchecked fclose"
fi
expect_finding "function over 100 lines" "$work/tidy.log" \
  "^firmware/src/long_function\.cpp:1: .*exceeds recommended size.*\[readability-function-size\]"
expect_finding "unchecked fclose" "$work/tidy.log" \
  "^hil/src/unchecked_close\.cpp:6: .*\[cert-err33-c\]"

# --- cppcheck -----------------------------------------------------------------------------------
tree="$work/cppcheck"
mkdir -p "$tree/firmware/src" "$tree/firmware/include"
cat >"$tree/firmware/src/past_the_end.cpp" <<'EOF'
int plantedPastTheEnd() {
  int values[4] = {1, 2, 3, 4};
  values[3] = 0;
  return values[0];
}
EOF
"$analysis" --cppcheck --source-dir "$tree" >"$work/cppcheck.clean.log" 2>&1 ||
  { cat "$work/cppcheck.clean.log" >&2; fail "cppcheck reports the tree without its defect"; }
sed -i 's/  values\[3\] = 0;/  values[4] = 0;/' "$tree/firmware/src/past_the_end.cpp"
if "$analysis" --cppcheck --source-dir "$tree" >"$work/cppcheck.log" 2>&1; then
  cat "$work/cppcheck.log" >&2
  fail "cppcheck passed a write past an array's end"
fi
expect_finding "write past an array's end" "$work/cppcheck.log" \
  "^firmware/src/past_the_end\.cpp:3: .*\[arrayIndexOutOfBounds\]"

# --- clang-format -------------------------------------------------------------------------------
tree="$work/format"
mkdir -p "$tree/firmware/src/esc"
cp "$src/.clang-format" "$tree/"
cp "$src/firmware/src/esc/dshot.cpp" "$tree/firmware/src/esc/"
"$analysis" --format --source-dir "$tree" >"$work/format.clean.log" 2>&1 ||
  { cat "$work/format.clean.log" >&2; fail "clang-format reports the tree's own dshot.cpp"; }
sed -i '0,/^namespace airtube/s//int  planted_misformatted=1;\nnamespace airtube/' \
  "$tree/firmware/src/esc/dshot.cpp"
line=$(grep -n 'planted_misformatted' "$tree/firmware/src/esc/dshot.cpp" | cut -d: -f1)
if "$analysis" --format --source-dir "$tree" >"$work/format.log" 2>&1; then
  fail "clang-format passed a misformatted line"
fi
expect_finding "misformatted line" "$work/format.log" \
  "^firmware/src/esc/dshot\.cpp:$line: not formatted .*\[clang-format\]"

echo "static analysis: every planted defect caught with its file and line"
