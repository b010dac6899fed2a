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

# --provision: one keyring a node, mode 600; the bridge's holds no key of the simulator's
# states, the flight computer's does (to check them), the recorder's holds every channel's (19:
# the hot standby's four and the route handover among them); the standby signs as itself only.
"$keygen" --provision "$work/a.key" "$work/keys" --prefix T_
for node in sim fc fc-b hil pil-bridge recorder; do
  [[ $(stat -c %a "$work/keys/$node.keys") == 600 ]] || fail "$node.keys mode"
  head -1 "$work/keys/$node.keys" | grep -qx "airtube-keyring 1" || fail "$node.keys header"
done
! grep -q "^key 1 T_STATE " "$work/keys/hil.keys" || fail "the bridge can sign states"
grep -q "^key 1 T_STATE " "$work/keys/fc.keys" || fail "the flight computer cannot check states"
[[ $(grep -c "^key " "$work/keys/recorder.keys") -eq 19 ]] || fail "the recorder's ring is not complete"
grep -q "^key 6 T_ESC_COMMAND_B " "$work/keys/fc-b.keys" || fail "the standby cannot sign its commands"
! grep -q "^key 2 T_ESC_COMMAND " "$work/keys/fc-b.keys" || fail "the standby can sign as A"
! grep -q "^key 6 " "$work/keys/fc.keys" || fail "A can sign as the standby"
grep -q "^key 6 T_ESC_COMMAND_B " "$work/keys/hil.keys" || fail "the bridge cannot check B's commands"
grep -q "^serial " "$work/keys/hil.keys" && ! grep -q "^serial " "$work/keys/fc.keys" ||
  fail "the serial link's key is the bridge's only"
echo "keygen: the provisioned rings hold what their nodes need and no more"
