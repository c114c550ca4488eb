#!/usr/bin/env bash
# The .deb on a clean Debian 12: cpack -G DEB, a minimal bookworm root made by debootstrap
# (its tarball cached in BUILD_DIR/debootstrap, so that reruns download nothing for it),
# `apt-get install -y ./twr-convoy_*.deb` inside it with chroot (apt pulls Fast DDS and the
# rest from the package's Depends), then a short lockstep convoy from the installed
# programs inside the root, in a network namespace of its own (loopback only), which must
# exit 0 and write its summary. Every mount (/proc, /dev, /dev/shm of the root) is made in
# a private mount namespace and unmounted by a trap on every path; the namespace itself
# ends with the test, so nothing stays mounted. Root only (debootstrap, chroot, mount
# namespaces), and Debian's package mirror must be reachable: else skipped with the reason.
# Prints the figures: debootstrap time, .deb size, apt-get time, installed sizes.
# Usage: chroot_test.sh BUILD_DIR DOMAIN [MIRROR]
set -euo pipefail
build=$(readlink -f "$1") domain=$2 mirror=${3:-http://deb.debian.org/debian}

skip() {
  echo "[  SKIPPED ] $1"
  if [ -n "${TWR_SKIP_NOTE:-}" ]; then mkdir -p "$(dirname "$TWR_SKIP_NOTE")"; echo "$1" >"$TWR_SKIP_NOTE"; fi
  exit 0
}
fail() { echo "FAIL: $*"; exit 1; }
# Seconds since $1 (a `date +%s.%N`), one decimal.
since() { awk -v a="$1" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }'; }
[ "$(id -u)" -eq 0 ] || skip "debootstrap, chroot and mounts need root (uid $(id -u))"
if ! command -v debootstrap >/dev/null; then
  echo "installing debootstrap (apt-get) ..."
  DEBIAN_FRONTEND=noninteractive apt-get install -y -q debootstrap >/dev/null ||
    skip "debootstrap is not installed and apt-get could not install it"
fi

work=$(mktemp -d /tmp/twr-chroot-test.XXXXXX)
root=$work/root
cleanup() {
  # The mounts live in the unshared namespace below, which has ended; never remove a
  # tree that still has a mount in it (a bound /dev).
  if grep -q " $root/" /proc/self/mounts; then
    echo "FAIL: still mounted under $root:"; grep " $root/" /proc/self/mounts
    exit 1
  fi
  rm -rf "$work"
}
trap cleanup EXIT

# The package.
(cd "$work" && cpack -G DEB --config "$build/CPackConfig.cmake" -B "$work/out") >"$work/cpack.log" 2>&1 ||
  { cat "$work/cpack.log"; fail "cpack -G DEB"; }
debs=("$work"/out/twr-convoy_*.deb)
[ -f "${debs[0]}" ] || { cat "$work/cpack.log"; fail "no twr-convoy_*.deb made"; }
deb=${debs[0]}
echo "package: $(basename "$deb"), $(stat -c %s "$deb") bytes"
echo "Depends: $(dpkg-deb -f "$deb" Depends)"

# The root: debootstrap's minbase variant of bookworm, from the cached tarball.
cache=$build/debootstrap
tarball=$cache/bookworm-minbase.tgz
mkdir -p "$cache/apt-archives/partial"
if ! [ -s "$tarball" ]; then
  t0=$(date +%s.%N)
  debootstrap --variant=minbase --make-tarball="$tarball.part" bookworm "$work/mk" "$mirror" \
    >"$work/tarball.log" 2>&1 || { tail -20 "$work/tarball.log"; rm -f "$tarball.part"; skip "debootstrap could not fetch bookworm from $mirror"; }
  mv "$tarball.part" "$tarball"
  rm -rf "$work/mk"
  echo "debootstrap tarball: $(stat -c %s "$tarball") bytes in $(since "$t0") s (cached in $tarball)"
fi
t0=$(date +%s.%N)
debootstrap --variant=minbase --unpack-tarball="$tarball" bookworm "$root" "$mirror" \
  >"$work/debootstrap.log" 2>&1 || { tail -30 "$work/debootstrap.log"; fail "debootstrap from $tarball"; }
echo "debootstrap (minbase bookworm from the cached tarball): $(since "$t0") s, root $(du -sxm "$root" | cut -f1) MiB"
cp /etc/resolv.conf "$root/etc/resolv.conf"
cp "$deb" "$root/tmp/"

# Inside a private mount namespace: mount, install, run; the trap unmounts on every path.
inside=$(cat <<'EOF'
set -euo pipefail
root=$1 deb=$2 domain=$3 work=$4 archives=$5
since() { awk -v a="$1" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }'; }
unmount() {
  for m in "$root/var/cache/apt/archives" "$root/dev/shm" "$root/dev" "$root/proc"; do
    if mountpoint -q "$m"; then umount "$m" || umount -l "$m"; fi
  done
}
trap unmount EXIT
mount -t proc proc "$root/proc"
mount --bind /dev "$root/dev"
mount -t tmpfs -o mode=1777,size=256m twr-shm "$root/dev/shm"
# apt's downloads are kept in the build tree too: a rerun fetches nothing it has.
mount --bind "$archives" "$root/var/cache/apt/archives"
installed() { chroot "$root" dpkg-query -W -f='${Installed-Size}\n' | awk '{ s += $1 } END { print s }'; }
before=$(installed)
t0=$(date +%s.%N)
chroot "$root" env DEBIAN_FRONTEND=noninteractive apt-get update -q >"$work/apt-update.log" 2>&1 ||
  { tail -20 "$work/apt-update.log"; echo "apt-get update in the root failed"; exit 1; }
chroot "$root" sh -c "cd /tmp && DEBIAN_FRONTEND=noninteractive apt-get install -y -q ./$deb" >"$work/apt-install.log" 2>&1 ||
  { tail -40 "$work/apt-install.log"; echo "apt-get install ./$deb in the root failed"; exit 1; }
echo "apt-get update + install ./$deb: $(since "$t0") s, $(grep -c '^Setting up ' "$work/apt-install.log") packages set up"
grep -E '^[0-9]+ upgraded, [0-9]+ newly installed' "$work/apt-install.log" || true
after=$(installed)
echo "installed: twr-convoy $(chroot "$root" dpkg-query -W -f='${Installed-Size}' twr-convoy) kB (its Installed-Size); with its dependencies $(( (after - before) / 1024 )) MiB (the Installed-Size of every package apt added)"
for p in libfastrtps2.9 libfastcdr1 libyaml-cpp0.7; do
  chroot "$root" dpkg-query -W -f='${Package} ${Version}\n' "$p" || { echo "apt did not install $p"; exit 1; }
done
# The convoy, from the installed programs only, in a network namespace with its own
# loopback (so no other DDS participant of this host sees it).
t0=$(date +%s.%N)
unshare -n sh -c 'ip link set lo up && exec chroot "$1" env -i PATH=/usr/bin:/bin HOME=/root sh -c "cd /tmp && twr-convoy --version && twr-convoy run --lockstep --followers 1 --duration 1 --domain $2 --out-dir /tmp/run --no-dashboard"' \
  sh "$root" "$domain" >"$work/run.log" 2>&1 || { cat "$work/run.log"; echo "the installed convoy failed"; exit 1; }
cat "$work/run.log"
echo "the installed convoy: exit 0 in $(since "$t0") s"
EOF
)
unshare -m --propagation private bash -c "$inside" inside "$root" "$(basename "$deb")" "$domain" "$work" "$cache/apt-archives" </dev/null ||
  fail "inside the root (see above)"
summary=$root/tmp/run/summary.json
[ -s "$summary" ] || fail "the convoy wrote no summary.json"
tr -d ' \n' <"$summary" | grep -q '"steps":1001' || fail "summary.json has no 1001 steps: $(head -c 400 "$summary")"
echo "summary: $(tr -d '\n' <"$summary" | head -c 300)"
echo "ok"
