#!/usr/bin/env bash
# The README's quick tour, as a newcomer follows it: each of its commands is in the README
# word for word, runs, and prints what the README says it prints. (Its flights write into the
# checkout's runs/, as they do for a user; runs/ is ignored.)
#   readme_tour_test.sh SOURCE_DIR
set -euo pipefail
src=$1
cd "$src"
fail() { echo "FAILED: $*" >&2; exit 1; }
readme=$(cat README.md)
step() {  # COMMAND EXPECTED...: COMMAND is in the README; its output holds every EXPECTED
  local command=$1 out
  shift
  [[ $readme == *"$command"* ]] || fail "the README's tour no longer has: $command"
  out=$(eval "$command" 2>&1) || fail "'$command' failed: $(tail -5 <<<"$out")"
  for expected in "$@"; do
    [[ $readme == *"$expected"* ]] || fail "the README does not say '$expected'"
    [[ $out == *"$expected"* ]] || fail "'$command' did not print '$expected': $(tail -5 <<<"$out")"
  done
  echo "tour: $command"
}
step "./tools/fly --route tools/routes/short_test.toml --out runs/short" \
  "1596 steps, landed, max box deviation 1.57 m, 0 tube-violation steps,"
step "./tools/fly --in-process --route tools/routes/short_test.toml --out runs/short-in-process" \
  "160 s (1596 steps, 2.7 km flown); max box deviation 1.59 m (box 9.0 m), 0 tube-violation steps"
step "./tools/fly --pil --route tools/routes/short_test.toml --out runs/short-m7"
step "tools/compare-runs runs/short runs/short-m7 --tol 0" "largest difference 0.000e+00"
step "./tools/campaign run tools/campaigns/short_dispersed.toml --jobs 2" \
  "campaign: 12 of 12 passed (100.0 %); worst deviation 3.37 m"
step "build/tools/airtube-report runs/short/flight.lcmlog --key-file runs/short/link.key --out runs/short-again" \
  "1596 steps, landed, max box deviation 1.57 m"
# (The tour's ctest line is this test's own kind: that its test exists is checked, not run.)
[[ $readme == *"ctest --test-dir build -R lcm:lockstep --output-on-failure"* ]] ||
  fail "the README's tour no longer runs one test"
ctest --test-dir build -N -R '^lcm:lockstep$' | grep -q "Total Tests: 1" ||
  fail "lcm:lockstep, the README's one test, is not a test"
echo "readme_tour_test: every command of the tour ran and printed what the README says"
