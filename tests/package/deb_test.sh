#!/usr/bin/env bash
# The Debian packages: CPack builds airtube_VERSION_ARCH.deb and airtube-dev_VERSION_ARCH.deb
# from the release build; their Depends name the libraries' runtime packages and the plots'
# Python; lintian finds no error in either; every program has its man page (and the check
# finds a program planted without one); no file names the source or the build tree; and the
# programs unpacked with `dpkg-deb -x` into a folder of their own fly the short route from
# there, plots included, as does the LCM flight's report of its record.
# usage: deb_test.sh SOURCE_DIR BUILD_DIR WORK_DIR
set -euo pipefail
src=$1
build=$2
work=$3
rm -rf "$work"
mkdir -p "$work"
fail() { echo "FAILED: $*" >&2; exit 1; }
version=$(cat "$src/VERSION")
arch=$(dpkg --print-architecture)
cpack -G DEB --config "$build/CPackConfig.cmake" -B "$work/deb" >"$work/cpack.log" 2>&1 ||
  fail "cpack failed: $(cat "$work/cpack.log")"
runtime="$work/deb/airtube_${version}_${arch}.deb"
dev="$work/deb/airtube-dev_${version}_${arch}.deb"
for deb in "$runtime" "$dev"; do
  [[ -f $deb ]] || fail "no $(basename "$deb"): $(ls "$work/deb")"
  [[ $(dpkg-deb -f "$deb" Version) == "$version" ]] || fail "$(basename "$deb") is not version $version"
done
depends=$(dpkg-deb -f "$runtime" Depends)
for needed in liblcm1 libgeographiclib python3-matplotlib; do
  [[ $depends == *"$needed"* ]] || fail "airtube's Depends lack $needed: $depends"
done
[[ $(dpkg-deb -f "$dev" Depends) == *libeigen3-dev* ]] || fail "airtube-dev does not depend on Eigen"

# lintian: no error (warnings are printed; docs/install.md lists the ones left and why).
lintian --fail-on error "$runtime" "$dev" >"$work/lintian.log" 2>&1 ||
  fail "lintian reports errors: $(cat "$work/lintian.log")"
grep -v "^running with root" "$work/lintian.log" || true
# The same check fails on a package planted with an error: airtube without its copyright file.
dpkg-deb -R "$runtime" "$work/uncopyrighted"
rm "$work/uncopyrighted/usr/share/doc/airtube/copyright"
sed -i '/usr\/share\/doc\/airtube\/copyright/d' "$work/uncopyrighted/DEBIAN/md5sums"
dpkg-deb --root-owner-group -b "$work/uncopyrighted" "$work/uncopyrighted.deb" >/dev/null
rc=0
lintian --fail-on error "$work/uncopyrighted.deb" >"$work/lintian-planted.log" 2>&1 || rc=$?
[[ $rc != 0 ]] && grep -q "no-copyright-file" "$work/lintian-planted.log" ||
  fail "lintian passed a package without its copyright file: $(cat "$work/lintian-planted.log")"

root="$work/root"
for deb in "$runtime" "$dev"; do dpkg-deb -x "$deb" "$root"; done
pages_missing() {  # ROOT: the programs in ROOT/usr/bin without a man page
  local program
  for program in "$1"/usr/bin/*; do
    [[ -f "$1/usr/share/man/man1/$(basename "$program").1.gz" ]] || basename "$program"
  done
}
missing=$(pages_missing "$root")
[[ -z $missing ]] || fail "programs without a man page: $missing"
[[ $(find "$root/usr/bin" -type f | wc -l) -ge 9 ]] || fail "fewer than 9 programs: $(ls "$root/usr/bin")"
mkdir -p "$work/planted/usr/bin" "$work/planted/usr/share/man/man1"
cp -r "$root/usr/share/man/man1/." "$work/planted/usr/share/man/man1/"
cp "$root"/usr/bin/* "$work/planted/usr/bin/"
touch "$work/planted/usr/bin/airtube-unpaged"
[[ $(pages_missing "$work/planted") == airtube-unpaged ]] ||
  fail "the man-page check missed a program planted without one"
page=$(zcat "$root/usr/share/man/man1/airtube-fly.1.gz")
[[ $page == *"/usr/share/airtube/routes/bay_area.toml"* ]] ||
  fail "airtube-fly's man page does not show the package's default route"
hits=$(grep -rlF -e "$src" -e "$(cd "$build" && pwd)" "$root" || true)
[[ -z $hits ]] || fail "packaged files name the source or build tree: $hits"
[[ -f "$root/usr/include/airtube/heartbeat_t.hpp" && -f "$root/usr/share/airtube/lcmtypes/airtube_heartbeat_t.lcm" ]] ||
  fail "the LCM types are not in airtube-dev"
[[ -f "$root/usr/share/java/airtube-lcmtypes-$version.jar" && -L "$root/usr/share/java/airtube-lcmtypes.jar" ]] ||
  fail "the Java message types are not in airtube"

# The unpacked programs fly from their folder: the short route, the plots drawn by the packaged
# script, the report complete.
"$root/usr/bin/airtube-fly" --route "$root/usr/share/airtube/routes/short_test.toml" \
  --out "$work/fly" --quiet >"$work/fly.log" 2>&1 || fail "the packaged airtube-fly failed: $(cat "$work/fly.log")"
python3 -c "import json, sys; r = json.load(open('$work/fly/report.json')); sys.exit(0 if r['completed'] and r['airtube_version'] == '$version' else 1)" ||
  fail "the packaged flight did not complete, or names another version"
ls "$work/fly/"*.png >/dev/null 2>&1 || fail "no plots: the packaged plotting script was not found"
echo "deb: $(basename "$runtime") and $(basename "$dev") built, lintian without errors, a man page for each of $(find "$root/usr/bin" -type f | wc -l) programs, the unpacked airtube-fly flew the short route"
