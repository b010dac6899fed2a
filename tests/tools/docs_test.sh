#!/usr/bin/env bash
# The documentation's checks fail on what they are for: a copy of README and docs/ with a broken
# link, a README of 301 lines, an option missing from the options reference, an issue number and
# a path outside the checkout is refused, each named by file and line (the tree itself passes:
# docs:check and docs:options_reference).
#   docs_test.sh SOURCE_DIR BUILD_DIR WORK_DIR
set -euo pipefail
src=$1 bin=$2 work=$3
fail() { echo "FAILED: $*" >&2; exit 1; }
rm -rf "$work" && mkdir -p "$work/tree"
# A copy of the checkout's files (tests/fuzz's corpus left out: thousands of small files).
(cd "$src" && git ls-files -z --cached --others --exclude-standard -- . ':!tests/fuzz/corpus' | xargs -0 cp --parents -t "$work/tree")
tree=$work/tree
"$src/tools/check-docs" --root "$tree" --bin-dir "$bin" >/dev/null || fail "the unchanged copy fails"

check() {  # EXPECTED: the copy must fail with it
  local rc=0 out
  out=$("$src/tools/check-docs" --root "$tree" --bin-dir "$bin") || rc=$?
  [[ $rc == 1 && $out == *"$1"* ]] || fail "wanted exit 1 with '$1', got $rc: $out"
}
cp "$tree/README.md" "$work/README.good"
printf '\nSee [the lost page](docs/no-such-page.md).\n' >>"$tree/README.md"
check "README.md:$(wc -l <"$tree/README.md"): link docs/no-such-page.md does not resolve"
cp "$work/README.good" "$tree/README.md"
while [[ $(wc -l <"$tree/README.md") -lt 301 ]]; do echo "padding" >>"$tree/README.md"; done
check "README.md: 301 lines (at most 300"
cp "$work/README.good" "$tree/README.md"
echo "This was done in issue 12." >>"$tree/docs/flying.md"
check "docs/flying.md:$(wc -l <"$tree/docs/flying.md"): names an issue number (issue 12)"
echo "The facts are in ../shared/seed/FACTS.md." >>"$tree/docs/solver.md"
check "docs/solver.md:$(wc -l <"$tree/docs/solver.md"): names a path outside the checkout"
echo "Run airtube-teleport first." >>"$tree/docs/lcm.md"
check "docs/lcm.md:$(wc -l <"$tree/docs/lcm.md"): names airtube-teleport, which the build does not have"

# The options reference: an option the programs have and the page does not.
cp "$src/docs/reference/options.md" "$work/options.md"
grep -v -- "--plant-mass-scale" "$work/options.md" >"$work/options-missing.md"
rc=0; out=$("$src/tools/options-reference" --check --bin-dir "$bin" --page "$work/options-missing.md") || rc=$?
[[ $rc == 1 && $out == *"+  --plant-mass-scale"* && $out == *"first in airtube-fly"* ]] ||
  fail "an option missing from the reference was not found (exit $rc): $out"
"$src/tools/options-reference" --check --bin-dir "$bin" --page "$work/options.md" >/dev/null ||
  fail "the reference itself does not check"
# The versions: a build folder whose airtube-fly says another version.
mkdir -p "$work/bin/tools/nodes"
for f in "$bin"/tools/airtube-* "$bin"/tools/nodes/airtube-*; do
  [[ -x $f && -f $f ]] && ln -s "$f" "$work/bin/${f#"$bin"/}"
done
rm "$work/bin/tools/airtube-fly"
printf '#!/bin/sh\necho "airtube-fly 9.9.9"\n' >"$work/bin/tools/airtube-fly"
chmod +x "$work/bin/tools/airtube-fly"
rc=0; out=$("$src/tools/options-reference" --versions --bin-dir "$work/bin") || rc=$?
[[ $rc == 1 && $out == *"airtube-fly --version: exit 0, printed 'airtube-fly 9.9.9'"* ]] ||
  fail "a program with another version was not found (exit $rc): $out"
echo "docs_test: a broken link, 301 lines, an issue number, an outside path, an unknown program, a missing option and a wrong version each refused"
