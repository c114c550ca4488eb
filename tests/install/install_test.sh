#!/usr/bin/env bash
# cmake --install into a temporary prefix, then a short lockstep convoy run from that prefix
# (P/bin/twr-convoy) inside a mount namespace where an empty tmpfs hides the source tree
# and the build tree: an installed program needs neither. Root only (a mount namespace);
# without it the test prints why and is skipped.
# Usage: install_test.sh SOURCE_DIR BUILD_DIR DOMAIN
set -euo pipefail
src=$(readlink -f "$1") build=$(readlink -f "$2") domain=$3

skip() {
  echo "[  SKIPPED ] $1"
  if [ -n "${TWR_SKIP_NOTE:-}" ]; then mkdir -p "$(dirname "$TWR_SKIP_NOTE")"; echo "$1" >"$TWR_SKIP_NOTE"; fi
  exit 0
}
fail() { echo "FAIL: $*"; exit 1; }
[ "$(id -u)" -eq 0 ] || skip "hiding the source and build trees needs a mount namespace: root only (uid $(id -u))"
# Configure's probe (tests/CMakeLists.txt) says where no private mount namespace can be made.
[ -z "${TWR_NO_MOUNT_NS:-}" ] || skip "hiding the source and build trees needs a mount namespace: $TWR_NO_MOUNT_NS"

work=$(mktemp -d /tmp/twr-install-test.XXXXXX)
trap 'rm -rf "$work"' EXIT
prefix=$work/prefix
cmake --install "$build" --prefix "$prefix" >"$work/install.log" || { cat "$work/install.log"; fail "cmake --install"; }

# What the prefix holds.
for f in bin/twr-sim bin/twr-leader bin/twr-follower bin/twr-monitor bin/twr-convoy bin/twr-plot \
  bin/twr-bench bin/twr-design bin/twr-paper bin/twr-make-pki bin/twr-discovery-server \
  share/twr-convoy/qos_profiles.xml share/twr-convoy/launch/demo.yaml; do
  [ -e "$prefix/$f" ] || fail "$f is not installed"
done
if grep -q '^TWR_MAN_PAGES:BOOL=ON' "$build/CMakeCache.txt"; then
  [ -s "$prefix/share/man/man1/twr-convoy.1" ] || fail "share/man/man1/twr-convoy.1 is not installed"
fi

# The run, with both trees hidden (the build tree first: it may lie inside the source tree).
unshare -m --propagation private bash -c '
  set -e
  mount -t tmpfs twr-hidden "$2"
  mount -t tmpfs twr-hidden "$1"
  if [ -e "$1/CMakeLists.txt" ] || [ -e "$2/CMakeCache.txt" ]; then echo "trees still visible"; exit 3; fi
  cd "$3"
  env -u TWR_QOS_PROFILES PATH=/usr/bin:/bin "$3/prefix/bin/twr-convoy" run --lockstep \
    --followers 2 --duration 2 --domain "$4" --out-dir "$3/run" --no-dashboard
' hide "$src" "$build" "$work" "$domain" >"$work/run.log" 2>&1 || { cat "$work/run.log"; fail "the convoy from the prefix"; }
cat "$work/run.log"
grep -q '"steps": *2001' "$work/run/summary.json" || grep -q '"steps":2001' "$work/run/summary.json" ||
  fail "summary.json has no 2001 steps: $(head -c 400 "$work/run/summary.json")"
echo "installed convoy ran: $(tr -d '\n' <"$work/run/summary.json" | head -c 200)"
