#!/usr/bin/env bash
# A cross build that runs its programs (aarch64 Linux under qemu-aarch64) installed into a fresh
# prefix: no installed file names the source or the build tree, and the consumer project
# (tests/package/consumer) cross-compiled against it alone certifies its step under the
# emulator. Run by that build's own ctest, once the build is complete.
# usage: cross_consumer_test.sh SOURCE_DIR BUILD_DIR WORK_DIR TOOLCHAIN_FILE EMULATOR...
set -euo pipefail
src=$1
build=$2
work=$3
toolchain=$4
shift 4
emulator=("$@")
rm -rf "$work"
mkdir -p "$work"
fail() { echo "FAILED: $*" >&2; exit 1; }
prefix="$work/prefix"
cmake --install "$build" --prefix "$prefix" --component firmware >"$work/install.log" ||
  fail "the install failed: $(cat "$work/install.log")"
hits=$(grep -rlF -e "$src" -e "$(cd "$build" && pwd)" "$prefix" || true)
[[ -z $hits ]] || fail "installed files name the source or build tree: $hits"
cmake -S "$src/tests/package/consumer" -B "$work/consumer" -DCMAKE_TOOLCHAIN_FILE="$toolchain" \
  -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release >"$work/consumer.log" 2>&1 &&
  cmake --build "$work/consumer" >>"$work/consumer.log" 2>&1 ||
  fail "the consumer does not build: $(cat "$work/consumer.log")"
"${emulator[@]}" "$work/consumer/mpc_one_step" || fail "the consumer's step is not certified"
echo "package: the $(basename "$toolchain" .cmake) install's consumer certified its step under ${emulator[0]}"
