#!/usr/bin/env bash
# scripts/make-pki touches only a directory it made: a directory holding other files (a
# home directory with documents/, bundles/ or ca/ of its own) is refused and left as it
# was; a second run on its own directory keeps the CA unless --force replaces it.
# Usage: make_pki_test.sh SOURCE_DIR
set -euo pipefail
pki=$(readlink -f "$1")/scripts/make-pki
work=$(mktemp -d /tmp/twr-make-pki-test.XXXXXX)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

# A directory make-pki did not make: refused with exit 2, naming it; nothing removed.
home=$work/home
mkdir -p "$home/documents" "$home/bundles" "$home/ca"
echo letter >"$home/documents/letter.txt"
echo mine >"$home/ca/cert.pem"
rc=0
"$pki" "$home" 1 >"$work/home.out" 2>&1 || rc=$?
[ "$rc" -eq 2 ] || { cat "$work/home.out"; fail "make-pki on a directory it did not make exited $rc (want 2)"; }
grep -q "$home" "$work/home.out" || { cat "$work/home.out"; fail "the refusal does not name $home"; }
[ "$(cat "$home/documents/letter.txt")" = letter ] || fail "$home/documents/letter.txt was removed"
[ "$(cat "$home/ca/cert.pem")" = mine ] || fail "$home/ca/cert.pem was replaced"
[ -d "$home/bundles" ] || fail "$home/bundles was removed"
echo "refused: $(head -1 "$work/home.out")"
# --force does not make it a directory of make-pki's.
rc=0
"$pki" --force "$home" 1 >"$work/home-force.out" 2>&1 || rc=$?
[ "$rc" -eq 2 ] || { cat "$work/home-force.out"; fail "--force on a directory it did not make exited $rc (want 2)"; }
[ "$(cat "$home/documents/letter.txt")" = letter ] || fail "--force removed $home/documents/letter.txt"
# --launch reads the file only after the check: it makes no bundles/ in a refused directory.
other=$work/other
mkdir -p "$other"
echo keep >"$other/notes.txt"
rc=0
"$pki" --launch /nonexistent.yaml "$other" >"$work/launch.out" 2>&1 || rc=$?
[ "$rc" -eq 2 ] || { cat "$work/launch.out"; fail "--launch on a directory it did not make exited $rc (want 2)"; }
[ ! -e "$other/bundles" ] || fail "--launch made $other/bundles in a directory it refused"

# A new directory (and an empty one): made, with the marker.
out=$work/pki
"$pki" "$out" 1 >"$work/first.out" 2>&1 || { cat "$work/first.out"; fail "make-pki on a new directory"; }
[ -s "$out/ca/cert.pem" ] && [ -s "$out/bundles/world/cert.pem" ] || fail "no CA or bundle in $out"
[ -f "$out/.twr-make-pki" ] || fail "no marker $out/.twr-make-pki"
mkdir -p "$work/empty"
"$pki" "$work/empty" 1 >"$work/empty.out" 2>&1 || { cat "$work/empty.out"; fail "make-pki on an empty directory"; }
first=$(openssl x509 -in "$out/ca/cert.pem" -noout -fingerprint)

# Its own directory again: the CA stays unless --force.
rc=0
"$pki" "$out" 2 >"$work/second.out" 2>&1 || rc=$?
[ "$rc" -eq 2 ] || { cat "$work/second.out"; fail "a second make-pki without --force exited $rc (want 2)"; }
grep -q -- "--force" "$work/second.out" || { cat "$work/second.out"; fail "the refusal does not name --force"; }
[ "$(openssl x509 -in "$out/ca/cert.pem" -noout -fingerprint)" = "$first" ] || fail "the CA was replaced without --force"
[ ! -e "$out/bundles/follower-2" ] || fail "bundles were made without --force"
echo "refused: $(head -1 "$work/second.out")"
"$pki" --force "$out" 2 >"$work/forced.out" 2>&1 || { cat "$work/forced.out"; fail "make-pki --force on its own directory"; }
[ "$(openssl x509 -in "$out/ca/cert.pem" -noout -fingerprint)" != "$first" ] || fail "--force kept the old CA"
[ -s "$out/bundles/follower-2/cert.pem" ] || fail "--force made no bundle for follower-2"
echo "make-pki: refused a foreign directory and a second CA; --force replaced its own"
