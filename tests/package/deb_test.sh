#!/usr/bin/env bash
# The Debian package from the build tree (cpack -G DEB, into a temporary directory): its
# Depends names Fast DDS (from dpkg-shlibdeps) and it holds the programs in /usr/bin, the
# share/twr-convoy files and the man pages.
# Usage: deb_test.sh BUILD_DIR
set -euo pipefail
build=$(readlink -f "$1")
fail() { echo "FAIL: $*"; exit 1; }
work=$(mktemp -d /tmp/twr-deb-test.XXXXXX)
trap 'rm -rf "$work"' EXIT
(cd "$work" && cpack -G DEB --config "$build/CPackConfig.cmake" -B "$work/out") >"$work/cpack.log" 2>&1 ||
  { cat "$work/cpack.log"; fail "cpack -G DEB"; }
debs=("$work"/out/twr-convoy_*.deb)
[ -f "${debs[0]}" ] || { cat "$work/cpack.log"; fail "no twr-convoy_*.deb made"; }
deb=${debs[0]}
echo "made $(basename "$deb") ($(stat -c %s "$deb") bytes)"
info=$(dpkg-deb -I "$deb")
echo "$info" | grep "^ [A-Z][A-Za-z-]*:"
depends=$(echo "$info" | sed -n 's/^ Depends: //p')
grep -q 'libfastrtps2\.9' <<<"$depends" || fail "Depends lacks libfastrtps2.9: $depends"
grep -q 'libyaml-cpp' <<<"$depends" || fail "Depends lacks libyaml-cpp: $depends"
grep -q 'gnuplot' <<<"$depends" || fail "Depends lacks gnuplot: $depends"
contents=$(dpkg-deb -c "$deb" | awk '{print $NF}')
for f in twr-sim twr-leader twr-follower twr-monitor twr-convoy twr-plot twr-bench twr-design \
  twr-paper twr-make-pki twr-discovery-server; do
  grep -qx "./usr/bin/$f" <<<"$contents" || fail "/usr/bin/$f is not in the package"
done
for f in share/twr-convoy/qos_profiles.xml share/twr-convoy/launch/demo.yaml; do
  grep -qx "./usr/$f" <<<"$contents" || fail "/usr/$f is not in the package"
done
if grep -q '^TWR_MAN_PAGES:BOOL=ON' "$build/CMakeCache.txt"; then
  grep -qx "./usr/share/man/man1/twr-convoy.1" <<<"$contents" || fail "the man pages are not in the package"
fi
echo "ok: Depends: $depends"
