#!/bin/sh
# Runs one multi-process test on a loopback and a /dev/shm of its own: a new network
# namespace (its own lo, so no other test's participants, ports or discovery traffic are
# seen) and a new mount namespace with a private tmpfs on /dev/shm (so the test's
# "nothing left in /dev/shm" check sees only its own processes' files). Both vanish with
# the test's last process. tests/integration/CMakeLists.txt registers the tests through
# this script when configure found that it works (root, util-linux's unshare, iproute2);
# otherwise the tests share the host's loopback and /dev/shm and run one at a time.
#
# Usage: isolate.sh NICE COMMAND [ARG...]
#   NICE   niceness of the test and its processes (real-time tests 0, the others more,
#          so that a lockstep test beside a real-time one takes only the spare CPU)
set -eu
if [ "$#" -lt 2 ]; then
  echo "usage: isolate.sh NICE COMMAND [ARG...]" >&2
  exit 2
fi
ip=$(command -v ip || echo /usr/sbin/ip)
nice_level=$1
shift
exec unshare --mount --net --propagation private -- sh -c '
  set -e
  mount -t tmpfs -o mode=1777 twr-test-shm /dev/shm
  "$0" link set lo up
  nice_level=$1
  shift
  exec nice -n "$nice_level" "$@"' "$ip" "$nice_level" "$@"
