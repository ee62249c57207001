#!/usr/bin/env bash
# End-to-end checks of `metapg evolve` on a tiny config: determinism across worker counts,
# kill -9 of the coordinator and of a worker followed by resume, and workers that segfault,
# hang or allocate without bound. Run as `evolve_test.sh path/to/metapg`.
set -u
metapg="$1"
here="$(cd "$(dirname "$0")" && pwd)"
source "$here/testdata/process_waits.sh"
config="$here/testdata/tiny_evolution.toml"
tmp=$(mktemp -d)
trap 'pkill -9 -f "$tmp" 2>/dev/null; rm -rf "$tmp"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

# evaluations of a store, without timings: one line per (hash, phase)
dump() { python3 "$here/testdata/dump_evaluations.py" "$1/experiment.db"; }
done_count() {
  python3 -c "import sqlite3,sys; print(sqlite3.connect(sys.argv[1]).execute(\"select count(*) from jobs where state='done'\").fetchone()[0])" "$1/experiment.db" 2>/dev/null || echo 0
}
wait_for_done() {  # dir, count, timeout seconds
  for _ in $(seq 1 $(( $3 * 10 ))); do
    [ "$(done_count "$1")" -ge "$2" ] && return 0
    sleep 0.1
  done
  return 1
}

"$metapg" evolve "$config" --out "$tmp/two" --workers 2 >"$tmp/two.log" 2>&1 || fail "2-worker run exited $?: $(tail -5 "$tmp/two.log")"
[ -f "$tmp/two/pareto.json" ] && [ -f "$tmp/two/pareto.csv" ] || fail "no pareto files"
ls "$tmp/two/graphs/"warm_start_*.txt >/dev/null 2>&1 || fail "no warm start equations"
grep -q "<- warm start" "$tmp/two.log" || fail "no Pareto table printed"
"$metapg" show "$tmp/two" | grep -q "<- warm start" || fail "show printed no table"
"$metapg" show "$tmp/two" --all | grep -q "<- warm start" || fail "show --all printed no table"

"$metapg" evolve "$config" --out "$tmp/one" --workers 1 >"$tmp/one.log" 2>&1 || fail "1-worker run exited $?"
[ "$(dump "$tmp/one")" = "$(dump "$tmp/two")" ] || fail "1 and 2 workers gave different stores"
cmp -s "$tmp/one/pareto.csv" "$tmp/two/pareto.csv" || fail "1 and 2 workers gave different Pareto sets"

"$metapg" evolve "$config" --out "$tmp/two" >/dev/null 2>&1 && fail "a second run into the same --out was not refused"

printf '[experiment]\npopulaton = 3\n' >"$tmp/typo.toml"
err=$("$metapg" evolve "$tmp/typo.toml" --out "$tmp/typo" 2>&1); rc=$?
[ $rc -eq 2 ] || fail "a config with an unknown key: exit $rc, expected 2"
grep -q "typo.toml:2:1: experiment.populaton: unknown key" <<<"$err" || fail "config error message: $err"
[ -e "$tmp/typo" ] && fail "a rejected config left an output directory behind"

# kill -9 of the coordinator mid-run, then resume
# Every job of this run sleeps a second first (a test-only fault that changes no result), so
# that the run is still going when the kill lands, however loaded the machine is.
METAPG_TEST_FAULT=slow METAPG_TEST_FAULT_HASH= \
  "$metapg" evolve "$config" --out "$tmp/killed" --workers 2 >"$tmp/killed.log" 2>&1 &
pid=$!
wait_for_done "$tmp/killed" 3 60 || fail "the run to be killed made no progress"
kill -0 $pid 2>/dev/null || fail "the run to be killed had already finished"
kill -9 $pid; wait $pid 2>/dev/null
workers_gone "$tmp/killed" || fail "workers outlived their coordinator"
before=$(done_count "$tmp/killed")
"$metapg" show "$tmp/killed" | grep -q "first front on training fitness" \
  || fail "show on an unfinished run printed no training front"
"$metapg" evolve --resume --out "$tmp/killed" >"$tmp/resume.log" 2>&1 || fail "resume exited $?: $(tail -5 "$tmp/resume.log")"
cmp -s "$tmp/killed/pareto.csv" "$tmp/two/pareto.csv" || fail "resumed run ended with another Pareto set"
[ "$(dump "$tmp/killed")" = "$(dump "$tmp/two")" ] || fail "resumed store differs (an evaluation lost or repeated)"
[ "$(grep '^summary:' "$tmp/resume.log")" = "$(grep '^summary:' "$tmp/two.log")" ] \
  || fail "resumed summary '$(grep '^summary:' "$tmp/resume.log")' differs from '$(grep '^summary:' "$tmp/two.log")'"
echo "coordinator killed after $before evaluations; resumed to the same Pareto set"

sed 's/population = 4/population = 5/' "$config" >"$tmp/changed.toml"
err=$("$metapg" evolve "$tmp/changed.toml" --out "$tmp/killed" --resume 2>&1) && fail "resume with a changed config was not refused"
grep -q "population: 4 -> 5" <<<"$err" || fail "refusal does not name the changed key: $err"

# kill -9 of a worker mid-run: the run still ends with the same Pareto set
METAPG_TEST_FAULT=slow METAPG_TEST_FAULT_HASH= \
  "$metapg" evolve "$config" --out "$tmp/worker" --workers 2 >"$tmp/worker.log" 2>&1 &
pid=$!
wait_for_done "$tmp/worker" 1 60
victim=$(pgrep -f "worker --store $tmp/worker" | head -1)
if [ -n "$victim" ]; then kill -9 "$victim"; else fail "no worker running to kill"; fi
wait $pid || fail "run with a killed worker exited non-zero"
cmp -s "$tmp/worker/pareto.csv" "$tmp/two/pareto.csv" || fail "killing a worker changed the Pareto set"

# workers that segfault, hang or allocate without bound cost only that evaluation
sac=$("$metapg" graph check sac | sed -n 's/^hash //p')
sed 's/evaluation_timeout_seconds = 20/evaluation_timeout_seconds = 3/' "$config" >"$tmp/short_timeout.toml"
for fault in segfault hang alloc; do
  METAPG_TEST_FAULT=$fault METAPG_TEST_FAULT_HASH=$sac \
    "$metapg" evolve "$tmp/short_timeout.toml" --out "$tmp/$fault" --workers 2 >"$tmp/$fault.log" 2>&1
  rc=$?
  # the warm start's validation fails too: the run finishes, then says so in one line, exit 4
  [ $rc -eq 4 ] || fail "$fault: run exited $rc, expected 4: $(tail -3 "$tmp/$fault.log")"
  grep -q "^error: evolve $tmp/$fault: 1 of [0-9]* evaluations failed; the first, rank [0-9]* ($sac): " \
    <<<"$(tail -1 "$tmp/$fault.log")" || fail "$fault: last line $(tail -1 "$tmp/$fault.log")"
  status=$(python3 -c "import sqlite3,sys; print(sqlite3.connect(sys.argv[1]).execute(\"select status, reason from evaluations where functional_hash=? and phase='train'\", (sys.argv[2],)).fetchone())" "$tmp/$fault/experiment.db" "$sac")
  grep -q "failed" <<<"$status" || fail "$fault: the faulty evaluation was not recorded as failed: $status"
  [ -f "$tmp/$fault/pareto.json" ] || fail "$fault: the run did not finish"
  echo "$fault: $status"
done

if [ $failures -eq 0 ]; then echo "evolve_test: all checks passed"; fi
exit $failures
