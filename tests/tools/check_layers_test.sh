#!/usr/bin/env bash
# tools/check-layers: the tree as it is passes; a copy of it with upward edges planted (an
# include of a layer above, a third-party header of a layer above, an unplaceable airtube
# header, a link to a target above) fails, and every planted edge is named by file and line.
# Usage: check_layers_test.sh SOURCE_DIR WORK_DIR
set -euo pipefail
src=$1 work=$2
checker="$src/tools/check-layers"
fail() { echo "FAILED: $*" >&2; exit 1; }

"$checker" --root "$src" || fail "the tree itself has an upward edge"

rm -rf "$work" && mkdir -p "$work/tree"
for layer in firmware sim hil tools; do
  cp -r "$src/$layer" "$work/tree/$layer"
done
rm -rf "$work/tree/tools/routes" "$work/tree/tools/fleets" "$work/tree/tools/campaigns"
tree=$work/tree
"$checker" --root "$tree" >/dev/null || fail "the unchanged copy fails"

plant() {  # FILE TEXT: appends TEXT to an existing file; prints the number of its line
  [[ -f $tree/$1 ]] || fail "no file $1 to plant an edge in"
  printf '%s\n' "$2" >>"$tree/$1"
  wc -l <"$tree/$1"
}
wind_line=$(plant sim/src/wind.cpp '#include "airtube/hil/lcm_bus.hpp"')
dynamics_line=$(plant sim/include/airtube/sim/wind.hpp '#include <lcm/lcm-cpp.hpp>')
firmware_line=$(plant firmware/src/model/linear_model.cpp '#include "airtube/route/flight_plan.hpp"')
relative_line=$(plant hil/src/esc_model.cpp '#include "../../tools/cli/include/airtube/cli/command_line.hpp"')
unplaced_line=$(plant hil/src/fc_node.cpp '#include "airtube/nowhere/thing.hpp"')
link_line=$(plant sim/CMakeLists.txt 'target_link_libraries(airtube_sim PUBLIC airtube_lcm_bus)')

rc=0
out=$("$checker" --root "$tree") || rc=$?
echo "$out"
[[ $rc == 1 ]] || fail "exit $rc with upward edges planted (wanted 1)"
for expected in \
    "sim/src/wind.cpp:$wind_line: sim includes hil (airtube/hil/lcm_bus.hpp)" \
    "sim/include/airtube/sim/wind.hpp:$dynamics_line: sim includes hil (lcm/lcm-cpp.hpp)" \
    "firmware/src/model/linear_model.cpp:$firmware_line: firmware includes tools (airtube/route/flight_plan.hpp)" \
    "hil/src/esc_model.cpp:$relative_line: hil includes tools" \
    "hil/src/fc_node.cpp:$unplaced_line: airtube/nowhere/thing.hpp: cannot place" \
    "sim/CMakeLists.txt:$link_line: airtube_sim (sim) links airtube_lcm_bus (hil)"; do
  [[ $out == *"$expected"* ]] || fail "not reported: $expected"
done
[[ $out == *"6 upward or unplaced edges"* ]] || fail "the count is not 6"
echo "check_layers_test: the tree passes; all 6 planted edges reported by file and line"
