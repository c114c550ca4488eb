#!/usr/bin/env bash
# Every command the build, the tests and the packaging run comes from a package that
# scripts/install-deps installs (directly or as a dependency, recommendations not counted:
# it installs with --no-install-recommends) or from an Essential package of Debian.
# Usage: install_deps_test.sh SOURCE_DIR
set -euo pipefail
src=$1
commands=(
  cmake cpack ctest c++ git pkg-config ninja fastddsgen java fastdds fast-discovery-server
  gnuplot tmux pgrep pkill ip ss unshare mount openssl help2man dpkg-shlibdeps file
  dpkg-deb clang++ sh bash xmllint idlc cc
)
listed=$(sed -n '/^packages=(/,/^)/p' "$src/scripts/install-deps" | sed -e 's/#.*//' -e 's/packages=(//' -e 's/)//' |
  tr -s ' \t' '\n' | sed '/^$/d')
closure=$(apt-cache depends --recurse --no-recommends --no-suggests --no-conflicts --no-breaks \
  --no-replaces --no-enhances $listed 2>/dev/null | sed -n 's/^\([a-z0-9][a-z0-9+.-]*\)\(:[a-z0-9]*\)\?$/\1/p' | sort -u)
essential=$(dpkg-query -W -f='${Package} ${Essential}\n' | awk '$2 == "yes" {print $1}')
fail=0
for c in "${commands[@]}"; do
  path=$(command -v "$c") || { echo "FAIL: '$c' is not installed"; fail=1; continue; }
  real=$(readlink -f "$path")
  owner=$(dpkg -S "$real" 2>/dev/null || dpkg -S "$path" 2>/dev/null || dpkg -S "${real#/usr}" 2>/dev/null ||
    dpkg -S "${path#/usr}" 2>/dev/null || true)
  pkg=${owner%%:*}
  pkg=${pkg%%,*}
  if [ -z "$pkg" ]; then echo "FAIL: '$c' ($real) belongs to no package"; fail=1; continue; fi
  if grep -qx "$pkg" <<<"$closure" || grep -qx "$pkg" <<<"$essential"; then
    echo "ok: $c from $pkg"
  else
    echo "FAIL: '$c' comes from $pkg, which scripts/install-deps does not install"
    fail=1
  fi
done
exit $fail
