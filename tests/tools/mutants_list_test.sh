#!/usr/bin/env bash
# The mutation campaign's list (tests/mutants.toml) still fits the code: every mutant's text
# occurs exactly once in its file (tools/mutants --list checks it), so an edit that moves a
# mutant's line fails here, not in the next campaign. And the check refuses a list whose text
# occurs twice, or not at all, naming the mutant.
# usage: mutants_list_test.sh SOURCE_DIR WORK_DIR
set -euo pipefail
src=$1
work=$2
rm -rf "$work"
mkdir -p "$work"
fail() { echo "FAILED: $*" >&2; exit 1; }
"$src/tools/mutants" --list >"$work/list.out" 2>&1 || fail "the list does not fit the code: $(cat "$work/list.out")"
tail -1 "$work/list.out"
bad_list() {  # NAME FIND EXPECTED
  cat >"$work/$1.toml" <<TOML
[[mutant]]
id = "$1"
file = "firmware/src/link/signature.cpp"
find = "$2"
replace = "x"
why = "a planted list error"
tests = "^airtube_firmware_tests:"
targets = "airtube_firmware_tests"
TOML
  local rc=0
  "$src/tools/mutants" --list --list-file "$work/$1.toml" >"$work/$1.out" 2>&1 || rc=$?
  [[ $rc == 2 ]] || fail "$1: exit $rc, not 2: $(cat "$work/$1.out")"
  grep -qF "$3" "$work/$1.out" || fail "$1: not refused with '$3': $(cat "$work/$1.out")"
}
bad_list twice "return AuthVerdict::kReplay;" "mutant 1 (twice): the text to change occurs 2 times"
bad_list nowhere "no such line in the file" "mutant 1 (nowhere): the text to change occurs 0 times"
echo "mutants: the list fits the code; texts found twice or not at all are refused"
