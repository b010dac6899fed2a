#!/usr/bin/env bash
# The installed package, used from outside the tree: `cmake --install` of the firmware component
# into a fresh prefix; no installed file names the source or the build tree; a CMake project of
# its own (tests/package/consumer) finds it with find_package(airtube 0.2), sets up the seed
# vehicle's MPC and certifies one step; asking for a version it is not (0.3) fails; and a
# program built with pkg-config's flags alone links the library and runs; the programs install
# with their data and fly from the prefix; the Cortex-M7 build installs and its consumer links
# heap-free.
# usage: package_test.sh SOURCE_DIR BUILD_DIR WORK_DIR
set -euo pipefail
src=$1
build=$2
work=$3
rm -rf "$work"
mkdir -p "$work"
fail() { echo "FAILED: $*" >&2; exit 1; }
prefix="$work/prefix"
cmake --install "$build" --prefix "$prefix" --component firmware >"$work/install.log" ||
  fail "the install failed: $(cat "$work/install.log")"
[[ -f "$prefix/lib/cmake/airtube/airtubeConfig.cmake" ]] || fail "no airtubeConfig.cmake"
[[ -f "$prefix/lib/pkgconfig/airtube-firmware.pc" ]] || fail "no airtube-firmware.pc"
grep -qF "kVersion[] = \"$(cat "$src/VERSION")\"" "$prefix/include/airtube/firmware/version.hpp" ||
  fail "the installed version header does not say $(cat "$src/VERSION")"
names_tree() {  # DIR: the files under DIR that name the source or the build tree
  grep -rlF -e "$src" -e "$(cd "$build" && pwd)" "$1" || true
}
hits=$(names_tree "$prefix")
[[ -z $hits ]] || fail "installed files name the source or build tree: $hits"
# The check itself finds a planted path.
mkdir -p "$work/planted/lib/cmake"
echo "set(_where \"$src/firmware/include\")" >"$work/planted/lib/cmake/planted.cmake"
[[ $(names_tree "$work/planted") == "$work/planted/lib/cmake/planted.cmake" ]] ||
  fail "the path check missed a planted path"
cxx=$(sed -n 's/^CMAKE_CXX_COMPILER:[A-Z]*=//p' "$build/CMakeCache.txt")
cmake -S "$src/tests/package/consumer" -B "$work/consumer" -DCMAKE_PREFIX_PATH="$prefix" \
  -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_BUILD_TYPE=Release >"$work/configure.log" 2>&1 ||
  fail "the consumer does not configure: $(cat "$work/configure.log")"
cmake --build "$work/consumer" >"$work/build.log" 2>&1 ||
  fail "the consumer does not build: $(cat "$work/build.log")"
"$work/consumer/mpc_one_step" || fail "the consumer's step is not certified"
rc=0
cmake -S "$src/tests/package/consumer" -B "$work/consumer-0.3" -DCMAKE_PREFIX_PATH="$prefix" \
  -DCMAKE_CXX_COMPILER="$cxx" -DAIRTUBE_WANTED_VERSION=0.3 >"$work/configure-0.3.log" 2>&1 || rc=$?
[[ $rc != 0 ]] || fail "find_package(airtube 0.3) was satisfied by $(cat "$src/VERSION")"
grep -q "compatible with requested version \"0.3\"" "$work/configure-0.3.log" ||
  fail "0.3 not refused for its version: $(cat "$work/configure-0.3.log")"
export PKG_CONFIG_PATH="$prefix/lib/pkgconfig"
[[ $(pkg-config --modversion airtube-firmware) == "$(cat "$src/VERSION")" ]] ||
  fail "pkg-config says version $(pkg-config --modversion airtube-firmware)"
# shellcheck disable=SC2046  # pkg-config's flags are words
"$cxx" -std=c++17 -O1 "$src/tests/package/pkg_config_user.cpp" -o "$work/pkg_config_user" \
  $(pkg-config --cflags --libs airtube-firmware) || fail "the pkg-config user does not build"
"$work/pkg_config_user" || fail "the pkg-config user's digest is wrong"
# The programs and their data, installed beside the library: no path of the tree in them
# (binaries included), their default route in the prefix, a flight of the short route from the
# prefix with its plots drawn by the installed script, and AIRTUBE_DATA_DIR obeyed.
cmake --install "$build" --prefix "$prefix" --component programs >"$work/install-programs.log" ||
  fail "the programs' install failed: $(cat "$work/install-programs.log")"
for program in airtube-fly airtube-sim airtube-fc airtube-hil airtube-recorder airtube-report; do
  [[ -x "$prefix/bin/$program" ]] || fail "$program not installed"
done
[[ -f "$prefix/share/airtube/routes/short_test.toml" ]] || fail "the routes not installed"
hits=$(names_tree "$prefix")
[[ -z $hits ]] || fail "installed files name the source or build tree: $hits"
help=$("$prefix/bin/airtube-fly" --help)  # whole, not piped into grep -q (SIGPIPE under pipefail)
[[ $help == *"TEXT:FILE=$prefix/share/airtube/routes/bay_area.toml"* ]] ||
  fail "the installed airtube-fly does not default to the prefix's route: $(grep -A1 -- --route <<<"$help")"
(cd "$work" && "$prefix/bin/airtube-fly" --route "$prefix/share/airtube/routes/short_test.toml" \
   --out "$work/fly" --quiet) || fail "the installed airtube-fly did not fly"
python3 -c "import json, sys; sys.exit(0 if json.load(open('$work/fly/report.json'))['completed'] else 1)" ||
  fail "the installed flight did not complete"
ls "$work/fly/"*.png >/dev/null 2>&1 || fail "no plots: the installed plotting script was not found"
mkdir -p "$work/data/routes"
help=$(AIRTUBE_DATA_DIR="$work/data" "$prefix/bin/airtube-fly" --help)
[[ $help == *"TEXT:FILE=$work/data/routes/bay_area.toml"* ]] || fail "AIRTUBE_DATA_DIR was not obeyed"

# The cross builds installed the same way, and the consumer cross-compiled against each.
install_cross() {  # PRESET: install build-PRESET's firmware into work/prefix-PRESET, checked
  local build="$src/build-$1" prefix="$work/prefix-$1"
  [[ -f "$build/CMakeCache.txt" ]] || fail "$build not configured: run the $1 preset first (./tools/test does)"
  cmake --install "$build" --prefix "$prefix" --component firmware >"$work/install-$1.log" ||
    fail "the $1 install failed: $(cat "$work/install-$1.log")"
  hits=$(names_tree "$prefix")
  [[ -z $hits ]] || fail "installed $1 files name the source or build tree: $hits"
}
cross_consumer() {  # PRESET DIR [CMAKE ARGS]: configure and build the consumer against that install
  local preset=$1 dir=$2
  shift 2
  cmake -S "$src/tests/package/consumer" -B "$dir" \
    -DCMAKE_TOOLCHAIN_FILE="$src/toolchain/arm-none-eabi-$preset.cmake" \
    -DCMAKE_PREFIX_PATH="$work/prefix-$preset" -DCMAKE_BUILD_TYPE=Release "$@" >"$dir.log" 2>&1 &&
    cmake --build "$dir" >>"$dir.log" 2>&1
}
# The Cortex-M7: linked as a bare-metal image with every allocation function left undefined;
# the same consumer with an allocation planted in it does not link.
install_cross cortex-m7
cross_consumer cortex-m7 "$work/consumer-m7" ||
  fail "the Cortex-M7 consumer does not build: $(cat "$work/consumer-m7.log")"
[[ $(arm-none-eabi-readelf -h "$work/consumer-m7/mpc_one_step" | sed -n 's/ *Machine: *//p') == ARM ]] ||
  fail "the Cortex-M7 consumer is not an ARM image"
rc=0
cross_consumer cortex-m7 "$work/consumer-m7-malloc" -DAIRTUBE_CONSUMER_PLANT_MALLOC=ON || rc=$?
[[ $rc != 0 ]] || fail "an allocation planted in the Cortex-M7 consumer linked"
grep -q "undefined reference to \`__wrap_malloc'" "$work/consumer-m7-malloc.log" ||
  fail "the planted allocation failed for another reason: $(cat "$work/consumer-m7-malloc.log")"
# The Cortex-M4F (float only, the solver placed by the image): its float consumer, defining the
# placed solver, links heap-free.
install_cross cortex-m4f
cross_consumer cortex-m4f "$work/consumer-m4f" -DAIRTUBE_CONSUMER_SCALAR=float ||
  fail "the Cortex-M4F consumer does not build: $(cat "$work/consumer-m4f.log")"
grep -q "AIRTUBE_BOARD_PLACES_SOLVER" "$work/prefix-cortex-m4f/lib/cmake/airtube/airtubeTargets.cmake" ||
  fail "the Cortex-M4F package does not carry the solver's placement"
echo "package: installed for the host, the Cortex-M7 and the Cortex-M4F; the CMake consumer (host: a certified step; Cortex-M7 and M4F: a heap-free link), the pkg-config user, the installed programs' flight and the checks pass"
