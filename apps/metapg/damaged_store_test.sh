#!/usr/bin/env bash
# A damaged or foreign experiment.db is bad input: `metapg show` and `metapg evolve --resume`
# exit 2 with one line that names the file, says it is damaged and what to do, and leave the
# file byte for byte as it was. Run as `damaged_store_test.sh path/to/metapg`.
set -u
metapg="$1"
here="$(cd "$(dirname "$0")" && pwd)"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

"$metapg" evolve "$here/testdata/tiny_evolution.toml" --out "$tmp/run" >"$tmp/run.log" 2>&1 \
  || { echo "FAIL: the run to damage exited $?: $(tail -3 "$tmp/run.log")"; exit 1; }
db="$tmp/run/experiment.db"
cp "$db" "$tmp/pristine.db"
size=$(stat -c %s "$db")

damage() {  # name, then the command that damages $db (run on a fresh copy)
  local name="$1"; shift
  cp "$tmp/pristine.db" "$db"; rm -f "$db-wal" "$db-shm"
  "$@"
  local before; before=$(sha256sum "$db")
  for cmd in "show $tmp/run" "evolve --resume --out $tmp/run"; do
    # shellcheck disable=SC2086
    err=$("$metapg" $cmd 2>&1 >/dev/null); rc=$?
    [ $rc -eq 2 ] || fail "$name, metapg $cmd: exit $rc, expected 2: $err"
    [ "$(printf '%s\n' "$err" | wc -l)" -eq 1 ] || fail "$name, metapg $cmd: not one line: $err"
    grep -qF "$db" <<<"$err" || fail "$name: the message does not name the file: $err"
    grep -qE "store is damaged|not a metapg experiment store" <<<"$err" || fail "$name: does not say damaged: $err"
    grep -qF "sqlite3 $db .recover" <<<"$err" || fail "$name: no .recover remedy: $err"
    grep -qF "a copy" <<<"$err" || fail "$name: no copy remedy: $err"
    grep -qF "re-run" <<<"$err" || fail "$name: no re-run remedy: $err"
    grep -q "internal error" <<<"$err" && fail "$name: reported as an internal error: $err"
    [ "$(sha256sum "$db")" = "$before" ] || fail "$name, metapg $cmd: the damaged file was modified"
  done
  echo "$name: $err"
}

damage "truncated to half" truncate -s $((size / 2)) "$db"
damage "truncated to 100 bytes" truncate -s 100 "$db"
damage "page 1 overwritten" dd if=/dev/urandom of="$db" bs=1 seek=100 count=64 conv=notrunc status=none
damage "a TOML file" cp "$here/testdata/tiny_evolution.toml" "$db"
garble_config() {
  python3 - "$db" <<'PY'
import sqlite3, sys
db = sqlite3.connect(sys.argv[1])
db.execute("update meta set value = substr(value, 1, 200) || '\x01[[[' where key = 'config'")
db.commit()
PY
}
damage "its config overwritten" garble_config

# 16 bytes overwritten anywhere: a clean table (the damage fell where nothing reads it) or
# the one-line error, never an internal error or a crash, never a modified file
step=$((size / 40))
for offset in $(seq 0 $step $((size - 16))); do
  cp "$tmp/pristine.db" "$db"; rm -f "$db-wal" "$db-shm"
  printf '\xa5\xa5\xa5\xa5\xa5\xa5\xa5\xa5\xa5\xa5\xa5\xa5\xa5\xa5\xa5\xa5' |
    dd of="$db" bs=1 seek="$offset" conv=notrunc status=none
  before=$(sha256sum "$db")
  err=$("$metapg" show "$tmp/run" 2>&1 >/dev/null); rc=$?
  [ $rc -eq 0 ] || [ $rc -eq 2 ] || fail "16 bytes at $offset: exit $rc: $err"
  [ $rc -eq 2 ] && { [ "$(sha256sum "$db")" = "$before" ] || fail "16 bytes at $offset: file modified"; }
done

if [ $failures -eq 0 ]; then echo "damaged_store_test: all checks passed"; fi
exit $failures
