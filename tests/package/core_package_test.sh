#!/usr/bin/env bash
# twr_core as a CMake package: the source configured with TWR_BUILD_DDS=OFF and
# BUILD_TESTING=OFF while Fast DDS, GoogleTest, ncurses, CLI11 and yaml-cpp are made
# unfindable (the core needs Eigen alone), built and installed into a temporary prefix;
# then tests/package/consumer, another project, finds it (find_package(twr_core)), links
# twr::core and runs.
# Usage: core_package_test.sh SOURCE_DIR
set -euo pipefail
src=$(readlink -f "$1")
fail() { echo "FAIL: $*"; exit 1; }
work=$(mktemp -d /tmp/twr-core-package-test.XXXXXX)
trap 'rm -rf "$work"' EXIT
step() { # name, command...
  local name=$1; shift
  "$@" >"$work/$name.log" 2>&1 || { cat "$work/$name.log"; fail "$name: $*"; }
}
step configure cmake -S "$src" -B "$work/build" -DCMAKE_BUILD_TYPE=Release -DTWR_BUILD_DDS=OFF \
  -DBUILD_TESTING=OFF -DCMAKE_DISABLE_FIND_PACKAGE_fastrtps=ON -DCMAKE_DISABLE_FIND_PACKAGE_fastcdr=ON \
  -DCMAKE_DISABLE_FIND_PACKAGE_GTest=ON -DCMAKE_DISABLE_FIND_PACKAGE_Curses=ON \
  -DCMAKE_DISABLE_FIND_PACKAGE_CLI11=ON -DCMAKE_DISABLE_FIND_PACKAGE_yaml-cpp=ON
step build cmake --build "$work/build" -j2
step install cmake --install "$work/build" --prefix "$work/prefix"
for f in include/twr/core/posture.hpp lib/cmake/twr_core/twr_coreConfig.cmake; do
  ls "$work"/prefix/$f "$work"/prefix/lib/*/cmake/twr_core/twr_coreConfig.cmake >/dev/null 2>&1 ||
    [ -e "$work/prefix/$f" ] || fail "$f is not installed"
done
ls "$work"/prefix/bin 2>/dev/null | grep -q . && fail "the core-only install has programs: $(ls "$work/prefix/bin")"
step consumer-configure cmake -S "$src/tests/package/consumer" -B "$work/consumer" \
  -DCMAKE_PREFIX_PATH="$work/prefix"
step consumer-build cmake --build "$work/consumer"
"$work/consumer/consumer" || fail "the consumer's result"
echo "ok: twr::core found in $work/prefix and used"
