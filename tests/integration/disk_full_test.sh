#!/usr/bin/env bash
# A real-time convoy whose output directory is a 64 KiB tmpfs: it fills within about a
# second. Every program that writes there must say what it lost, at once and with its
# errno, and the run must not exit 0: world.csv ends at its last complete row,
# recording.mcap at its last complete chunk (or is whole), summary.json is complete or
# absent (and then stderr says why), the world runs to its last step, and the launcher
# exits 1 naming what was lost. Root only (a tmpfs mount); without it the test prints why
# and is skipped. The mount is undone on every exit path.
# Usage: disk_full_test.sh TWR_CONVOY DOMAIN WORK_DIR
set -uo pipefail
convoy=$1 domain=$2 work=$3

skip() {
  echo "[  SKIPPED ] $1"
  if [ -n "${TWR_SKIP_NOTE:-}" ]; then mkdir -p "$(dirname "$TWR_SKIP_NOTE")"; echo "$1" >"$TWR_SKIP_NOTE"; fi
  exit 0
}
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
[ "$(id -u)" -eq 0 ] || skip "a 64 KiB tmpfs for the output directory needs a mount: root only (uid $(id -u))"

rm -rf "$work"
mkdir -p "$work/out"
out=$work/out
if ! mount -t tmpfs -o size=64k,mode=0755 twr-disk-full "$out"; then
  skip "mount -t tmpfs -o size=64k failed (no tmpfs mounts here)"
fi
trap 'umount "$out" 2>/dev/null || umount -l "$out"' EXIT
# The launcher (and through PR_SET_PDEATHSIG its children) ends within 60 s at the latest.
rc=0
timeout -k 5 60 "$convoy" run --followers 2 --rate 100 --duration 4 --no-dashboard \
  --transport udp-loopback --domain "$domain" --out-dir "$out" \
  >"$work/stdout.txt" 2>"$work/stderr.txt" || rc=$?
echo "twr-convoy exited $rc; stderr:"
cat "$work/stderr.txt"
echo "files left on the 64 KiB tmpfs:"
ls -la "$out" "$out/logs" 2>/dev/null
df -k "$out" | tail -1

[ "$rc" -eq 1 ] || fail "twr-convoy exited $rc on a full disk (want 1)"
grep -q "No space left on device (errno 28)" "$work/stderr.txt" ||
  fail "the launcher's stderr does not name the lost write and its errno"

# The world: its error at once (echoed by the launcher as [world] lines), its last step
# reached (400 steps), and world.csv cut at a row boundary.
if ! grep -q "^\[world\] twr-sim: error: --record: writing '$out/world.csv' failed at t = .*No space left on device (errno 28)" "$work/stdout.txt"; then
  fail "the world did not report its failed write of world.csv with its errno"
fi
grep -q "^\[world\] twr-sim: 400 steps in" "$work/stdout.txt" ||
  fail "the world did not run its 400 steps to the end"
if [ -s "$out/world.csv" ]; then
  fields=$(head -1 "$out/world.csv" | awk -F, '{print NF}')
  bad=$(awk -F, -v n="$fields" 'NF != n' "$out/world.csv" | wc -l)
  [ "$bad" -eq 0 ] || fail "world.csv holds $bad rows with a field count other than its header's $fields"
  [ "$(tail -c 1 "$out/world.csv" | od -An -c | tr -d ' ')" = '\n' ] || fail "world.csv ends inside a row"
  echo "world.csv: $(($(wc -l <"$out/world.csv") - 1)) whole rows, to t = $(tail -1 "$out/world.csv" | cut -d, -f1) s"
fi

# The recorder: whole (ends with the MCAP magic) or cut at its last complete chunk after a
# reported error.
if [ -s "$out/recording.mcap" ]; then
  if [ "$(tail -c 8 "$out/recording.mcap" | od -An -tx1 | tr -d ' \n')" != 894d434150300d0a ]; then
    grep -q "^\[monitor\] recording: error: writing '$out/recording.mcap' failed: .*(errno 28)" "$work/stdout.txt" ||
      fail "recording.mcap is not whole and the monitor reported no failed write"
  fi
fi

# The summary: written whole and named, or absent and its loss on stderr.
summary=$out/summary.json
if grep -q "summary in $summary" "$work/stdout.txt"; then
  [ -s "$summary" ] && [ "$(tail -c 2 "$summary" | head -c 1)" = "}" ] ||
    fail "\"summary in $summary\" over an empty or cut file"
  grep -q '"lost"' "$summary" || fail "summary.json does not say what was lost"
else
  [ ! -e "$summary" ] || fail "summary.json left unnamed (cut or empty: $(wc -c <"$summary") bytes)"
  # Not written (the disk still full), or nothing to summarize (world.csv and
  # recording.mcap cut before their first row): stderr says which.
  grep -q "summary not written: writing '$summary' failed: .*(errno 28)\|no summary: neither .* holds a row" \
    "$work/stderr.txt" || fail "no summary and stderr does not say why"
fi
[ "$failures" -eq 0 ] || exit 1
echo "disk full: twr-convoy exited 1 and named every loss"
