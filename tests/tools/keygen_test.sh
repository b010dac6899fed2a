#!/usr/bin/env bash
# tools/keygen's file rules: a new key has mode 600 from its first byte and appears in one step;
# an existing file is kept without --force; a symbolic link is never written through (nor read
# by --slot); --force replaces the file itself, atomically, still 600.
# Usage: keygen_test.sh SOURCE_DIR WORK_DIR
set -euo pipefail
src=$1 work=$2
rm -rf "$work" && mkdir -p "$work"
keygen="$src/tools/keygen"
fail() { echo "FAILED: $*" >&2; exit 1; }

umask 022  # a permissive umask must not matter
"$keygen" "$work/a.key"
[[ $(stat -c %a "$work/a.key") == 600 ]] || fail "new key mode $(stat -c %a "$work/a.key")"
grep -Eq '^[0-9a-f]{64}$' "$work/a.key" || fail "not one line of 64 hex digits"
first=$(cat "$work/a.key")

out=$("$keygen" "$work/a.key" 2>&1) && fail "an existing key was replaced without --force"
[[ $out == *"exists; use --force"* ]] || fail "no reason given: $out"
[[ $(cat "$work/a.key") == "$first" ]] || fail "the existing key changed"

echo "precious" >"$work/target"
ln -s "$work/target" "$work/link.key"
out=$("$keygen" --force "$work/link.key" 2>&1) && fail "wrote through a symbolic link"
[[ $out == *"symbolic link"* ]] || fail "no reason given: $out"
[[ $(cat "$work/target") == precious ]] || fail "the link's target was written"
out=$("$keygen" --slot "$work/link.key" "$work/slot" 2>&1) && fail "read a key through a link"
[[ $out == *"symbolic link"* ]] || fail "no reason given: $out"

chmod 644 "$work/a.key"
"$keygen" --force "$work/a.key"
[[ $(stat -c %a "$work/a.key") == 600 ]] || fail "replaced key mode $(stat -c %a "$work/a.key")"
[[ $(cat "$work/a.key") != "$first" ]] || fail "--force kept the old key"
[[ -z $(find "$work" -name '.a.key.*') ]] || fail "a temporary file was left behind"

out=$("$keygen" --slot "$work/target" "$work/slot" 2>&1) && fail "a mode-644 file read as a key"
echo "keygen: every file rule holds"
