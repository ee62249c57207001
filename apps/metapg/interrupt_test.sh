#!/usr/bin/env bash
# Ctrl-C during `metapg evolve`, for real: SIGINT to the coordinator while evaluations run
# stops the workers, puts their jobs back in the queue with no attempt counted, prints how to
# resume and exits 130; a second SIGINT stops at once; either way a resume finishes with the
# Pareto set and the summary of an uninterrupted run. Run as `interrupt_test.sh metapg`.
set -u
metapg="$1"
here="$(cd "$(dirname "$0")" && pwd)"
config="$here/testdata/interrupt_evolution.toml"
tmp=$(mktemp -d)
trap 'pkill -9 -f "$tmp" 2>/dev/null; rm -rf "$tmp"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

query() {  # dir, sql: prints the rows, one per line, fields joined by '|'
  python3 - "$1/experiment.db" "$2" <<'PY' 2>/dev/null
import sqlite3, sys
for row in sqlite3.connect(sys.argv[1]).execute(sys.argv[2]):
    print("|".join(str(x) for x in row))
PY
}
wait_for() {  # dir, sql that prints 1 when ready, timeout seconds
  for _ in $(seq 1 $(( $3 * 10 ))); do
    [ "$(query "$1" "$2")" = "1" ] && return 0
    sleep 0.1
  done
  return 1
}
summary() { grep '^summary:' "$1"; }
source "$here/testdata/process_waits.sh"

"$metapg" evolve "$config" --out "$tmp/reference" >"$tmp/reference.log" 2>&1 \
  || fail "uninterrupted run exited $?: $(tail -3 "$tmp/reference.log")"
summary "$tmp/reference.log" >/dev/null || fail "no summary line: $(tail -3 "$tmp/reference.log")"

# one Ctrl-C while a generation-1 (or later) evaluation runs. An evaluation can finish between
# the check that one runs and the signal (seen on a loaded machine: "put 0 running evaluation(s)
# back"); then nothing was running to requeue, and the run is tried again, up to three times.
for attempt in 1 2 3; do
  [ $attempt -gt 1 ] && { workers_gone "$tmp/once" || fail "workers outlived attempt $((attempt - 1))"; }
  rm -rf "$tmp/once"
  "$metapg" evolve "$config" --out "$tmp/once" >"$tmp/once.log" 2>&1 &
  pid=$!
  running=""
  for _ in $(seq 1 600); do
    if [ "$(query "$tmp/once" "select count(*) >= 3 from jobs where phase = 'train'")" = "1" ]; then
      running=$(query "$tmp/once" "select id from jobs where state = 'running' order by id")
      [ -n "$running" ] && break
    fi
    kill -0 $pid 2>/dev/null || break
    sleep 0.1
  done
  [ -n "$running" ] || fail "the run to interrupt made no progress"
  kill -INT $pid
  wait $pid; rc=$?
  grep -q '^interrupted: .* put 0 running evaluation' "$tmp/once.log" || break
  [ $attempt -lt 3 ] && echo "note: the evaluations seen running finished before the Ctrl-C (attempt $attempt); again"
done
[ $rc -eq 130 ] || fail "after Ctrl-C: exit $rc, expected 130"
line=$(grep '^interrupted:' "$tmp/once.log")
[ "$(grep -c '^interrupted:' "$tmp/once.log")" -eq 1 ] || fail "expected one 'interrupted:' line: $(tail -3 "$tmp/once.log")"
grep -qF "resume with: metapg evolve --resume --out $tmp/once" <<<"$line" || fail "no resume hint: $line"
workers_gone "$tmp/once" || fail "workers outlived the interrupted coordinator"
[ "$(query "$tmp/once" "select count(*) from jobs where state = 'running'")" = "0" ] \
  || fail "jobs left running after Ctrl-C: $(query "$tmp/once" "select id, state from jobs")"
[ "$(query "$tmp/once" "select coalesce(sum(attempts), 0) from jobs")" = "0" ] \
  || fail "Ctrl-C charged an attempt: $(query "$tmp/once" "select id, state, attempts, last_error from jobs")"
requeued=0
for id in $running; do
  state=$(query "$tmp/once" "select state from jobs where id = $id")
  [ "$state" = "queued" ] && requeued=$((requeued + 1))
  [ "$state" = "queued" ] || [ "$state" = "done" ] || fail "job $id was running, is now $state"
done
[ $requeued -ge 1 ] || fail "no running job went back to the queue (running were: $running)"
grep -qF "put $requeued running evaluation(s) back in the queue" <<<"$line" \
  || echo "note: $requeued of the jobs seen running were requeued; the message says: $line"
"$metapg" evolve --resume --out "$tmp/once" >"$tmp/once-resume.log" 2>&1 \
  || fail "resume after Ctrl-C exited $?: $(tail -3 "$tmp/once-resume.log")"
cmp -s "$tmp/once/pareto.csv" "$tmp/reference/pareto.csv" || fail "interrupted and resumed: another Pareto set"
[ "$(summary "$tmp/once-resume.log")" = "$(summary "$tmp/reference.log")" ] \
  || fail "summary after resume '$(summary "$tmp/once-resume.log")' differs from '$(summary "$tmp/reference.log")'"
# the last status line counts the whole experiment too
children() { grep -o 'children [0-9]* (cache hits [0-9]*, invalid [0-9]*)  diverged [0-9]*' "$1" | tail -1; }
[ "$(children "$tmp/once-resume.log")" = "$(children "$tmp/reference.log")" ] \
  || fail "status after resume '$(children "$tmp/once-resume.log")' differs from '$(children "$tmp/reference.log")'"
echo "one Ctrl-C: $line"

# two Ctrl-C in a row: stops at once, and a resume still finishes the same
"$metapg" evolve "$config" --out "$tmp/twice" >"$tmp/twice.log" 2>&1 &
pid=$!
wait_for "$tmp/twice" "select sum(state = 'running') >= 1 from jobs" 60 || fail "the run to interrupt twice made no progress"
kill -INT $pid; kill -INT $pid
start=$(date +%s.%N)
wait $pid; rc=$?
stopped=$(date +%s.%N)
[ $rc -eq 130 ] || fail "after two Ctrl-C: exit $rc, expected 130"
# the bound catches a second Ctrl-C that does not stop the run (which would go on for
# minutes); it is not a speed test, which a loaded machine could fail (once 5 s, measured
# in whole seconds)
python3 -c "import sys; sys.exit(0 if $stopped - $start < 30 else 1)" \
  || fail "two Ctrl-C took $(python3 -c "print(round($stopped - $start, 1))") s to stop"
workers_gone "$tmp/twice" || fail "workers outlived the coordinator stopped twice"
"$metapg" evolve --resume --out "$tmp/twice" >"$tmp/twice-resume.log" 2>&1 \
  || fail "resume after two Ctrl-C exited $?: $(tail -3 "$tmp/twice-resume.log")"
cmp -s "$tmp/twice/pareto.csv" "$tmp/reference/pareto.csv" || fail "stopped twice and resumed: another Pareto set"
[ "$(query "$tmp/twice" "select coalesce(sum(attempts), 0) from jobs")" = "0" ] || fail "two Ctrl-C charged an attempt"
echo "two Ctrl-C: $(grep -E '^interrupted' "$tmp/twice.log" | tr '\n' ' ')"

if [ $failures -eq 0 ]; then echo "interrupt_test: all checks passed"; fi
exit $failures
