#!/usr/bin/env bash
# End-to-end checks of an experiment on a PostgreSQL store with workers of their own (as a
# cluster runs it, docs/CLUSTER.md), against a real server this test starts
# (scripts/pg-test-server): 3 workers give the same Pareto set and stored evaluations as
# SQLite with 1 worker; so does a run through kill -9 of a worker, SIGTERM of a worker (its
# job goes back uncharged), a worker frozen with SIGSTOP past its lease (its late write is
# fenced out), a PostgreSQL restart, and kill -9 of the coordinator followed by a resume.
# Run as `cluster_test.sh path/to/metapg`.
set -u
metapg="$1"
here="$(cd "$(dirname "$0")" && pwd)"
tmp=$(mktemp -d)
pgdir=$(mktemp -d)  # its own: under root the server runs as postgres, which cannot enter $tmp
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -9 "$p" 2>/dev/null; done
  "$here/../../scripts/pg-test-server" stop "$pgdir" >/dev/null 2>&1
  rm -rf "$tmp"
}
trap cleanup EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

# more jobs than tiny_evolution; attempts enough that the injected faults never exhaust a
# job's. The workers of the faulty run wait 2 s before each job (METAPG_TEST_FAULT=slow), so
# that the faults land while they hold jobs.
sed -e 's/generations = 2/generations = 4/' -e 's/population = 4/population = 6/' \
    -e 's/offspring = 4/offspring = 6/' -e 's/max_attempts = 2/max_attempts = 6/' \
    "$here/testdata/tiny_evolution.toml" >"$tmp/cluster.toml"
config="$tmp/cluster.toml"

uri=$("$here/../../scripts/pg-test-server" start "$pgdir" $$) || { echo "FAIL: no PostgreSQL server"; exit 1; }
sql() { psql "$uri" -tAq -c "$1" 2>/dev/null; }

# evaluations of a SQLite store, without timings: one line per (hash, phase)
dump() { python3 "$here/testdata/dump_evaluations.py" "$1"; }
done_count() { sql "select count(*) from $1.jobs where state = 'done'" || echo 0; }
wait_until() {  # seconds, command...: polls every 0.1 s
  local limit=$(( $1 * 10 )); shift
  for _ in $(seq 1 $limit); do "$@" && return 0; sleep 0.1; done
  return 1
}
done_at_least() { [ "$(done_count "$1")" -ge "$2" ]; }
holds_a_job() { [ "$(sql "select count(*) from $1.jobs where state = 'running' and lease_owner = '$2'")" = 1 ]; }
start_worker() {  # experiment, name
  METAPG_TEST_FAULT=${slow:-} METAPG_TEST_FAULT_HASH="" "$metapg" worker --store "$uri&experiment=$1" --name "$2" >"$tmp/$2.log" 2>&1 &
  pids+=($!)
  eval "pid_$2=$!"
}

# the reference: SQLite, one local worker
"$metapg" evolve "$config" --out "$tmp/ref" --workers 1 >"$tmp/ref.log" 2>&1 || fail "SQLite run exited $?: $(tail -3 "$tmp/ref.log")"
ref=$(dump "$tmp/ref/experiment.db")
[ -n "$ref" ] || fail "the reference store holds no evaluations"

# three workers of their own, started before the coordinator, and a coordinator without any
for w in a1 a2 a3; do start_worker three $w; done
"$metapg" evolve "$config" --out "$tmp/three" --store "$uri&experiment=three" --workers 0 >"$tmp/three.log" 2>&1 \
  || fail "PostgreSQL run exited $?: $(tail -3 "$tmp/three.log")"
for w in a1 a2 a3; do
  eval "p=\$pid_$w"
  wait_until 30 bash -c "! kill -0 $p 2>/dev/null" || fail "worker $w did not exit after the experiment finished"
  wait "$p"; rc=$?
  [ $rc -eq 0 ] || fail "worker $w exited $rc: $(tail -2 "$tmp/$w.log")"
done
grep -q "the experiment is finished" "$tmp/a1.log" || fail "worker a1 did not say the experiment finished"
cmp -s "$tmp/three/pareto.csv" "$tmp/ref/pareto.csv" || fail "3 PostgreSQL workers gave another Pareto set than 1 SQLite worker"
"$metapg" store copy "$uri&experiment=three" "$tmp/three.db" >/dev/null || fail "store copy to SQLite failed"
[ "$(dump "$tmp/three.db")" = "$ref" ] || fail "3 PostgreSQL workers stored other evaluations than 1 SQLite worker"
"$metapg" show "$uri&experiment=three" | grep -q "<- warm start" || fail "show on a URI printed no table"
"$metapg" report "$uri&experiment=three" --out "$tmp/three-report.html" >/dev/null \
  || fail "report on a URI failed"
grep -q 'data-card=' "$tmp/three-report.html" || fail "the report of a URI store has no algorithm card"
"$metapg" report "$uri&experiment=three" >/dev/null 2>&1; rc=$?
[ $rc -eq 2 ] || fail "report on a URI without --out: exit $rc, expected 2"
echo "3 workers on PostgreSQL: same Pareto set and evaluations as 1 worker on SQLite"

# a worker refuses, in one line, a store written by another engine
engine=$(sql "select value from three.meta where key = 'engine'")
sql "update three.meta set value = 'metapg engine 0, oneDNN 0.0.0' where key = 'engine'"
err=$("$metapg" worker --store "$uri&experiment=three" --name old 2>&1); rc=$?
[ $rc -eq 2 ] || fail "a worker on a store of another engine exited $rc, expected 2: $err"
[ "$(wc -l <<<"$err")" -eq 1 ] && grep -q "written by metapg engine 0" <<<"$err" \
  || fail "the refusal is not one line naming the store's engine: $err"
sql "update three.meta set value = '$engine' where key = 'engine'"

# the same run through faults
slow=slow
for w in b1 b2 b3; do start_worker chaos $w; done
"$metapg" evolve "$config" --out "$tmp/chaos" --store "$uri&experiment=chaos" --workers 0 >"$tmp/chaos1.log" 2>&1 &
coordinator=$!; pids+=($coordinator)

wait_until 120 holds_a_job chaos b1 || fail "worker b1 never held a job"
kill -9 "$pid_b1"
start_worker chaos b4

wait_until 120 holds_a_job chaos b3 || fail "worker b3 never held a job"
held=$(sql "select id || '|' || attempts from chaos.jobs where state = 'running' and lease_owner = 'b3'")
kill -TERM "$pid_b3"
# "at once" is what its log shows below (it gave its job back instead of finishing it); the
# bound only catches a worker that ignores SIGTERM
wait_until 60 bash -c "! kill -0 $pid_b3 2>/dev/null" || fail "worker b3 did not exit on SIGTERM"
wait "$pid_b3"; rc=$?
[ $rc -eq 0 ] || fail "worker b3 exited $rc on SIGTERM"
given_back=$(sed -n 's/.*gave job \([0-9]*\) back.*/\1/p' "$tmp/b3.log")
[ -n "$given_back" ] || fail "worker b3 gave no job back on SIGTERM: $(cat "$tmp/b3.log")"
# (checked now: the job may meet a later fault of this test)
# (the job may have been charged before, by the kill -9 above)
back=$(sql "select id || '|' || attempts, coalesce(lease_owner, '') <> 'b3' from chaos.jobs where id = ${given_back:-0}")
if [ "${held%%|*}" = "$given_back" ]; then
  [ "$back" = "$held|t" ] || fail "the job given back on SIGTERM (id|attempts $held) was charged an attempt or kept its lease: $back"
else  # b3 moved to its next job between the query and the signal (rare): no attempts to compare
  echo "note: b3 held job ${held%%|*} when queried, gave back $given_back; checked its lease only"
  [ "${back##*|}" = t ] || fail "the job given back on SIGTERM kept its lease: $back"
fi
start_worker chaos b5

# freeze b2 while it holds a job, and only then read which: read first, and a loaded machine
# may let it finish that job before the signal lands (seen under a CPU hog)
frozen=""
for _ in $(seq 1 20); do
  wait_until 120 holds_a_job chaos b2 || break
  kill -STOP "$pid_b2"
  frozen=$(sql "select id from chaos.jobs where state = 'running' and lease_owner = 'b2'")
  [ -n "$frozen" ] && break
  kill -CONT "$pid_b2"  # it finished the job just before the signal: try the next one
done
[ -n "$frozen" ] || fail "worker b2 never held a job to freeze"
# past its 4 s lease the coordinator requeues the job and another worker takes it: wait
# for that to be seen, not for a guessed time that a loaded machine may not keep
left_b2() { [ "$(sql "select coalesce(lease_owner, '') <> 'b2' or state <> 'running' from chaos.jobs where id = ${frozen:-0}")" = t ]; }
wait_until 120 left_b2 || fail "the frozen worker b2 kept job ${frozen:-?} past its lease"
kill -CONT "$pid_b2"

"$here/../../scripts/pg-test-server" restart "$pgdir" || fail "PostgreSQL did not restart"
n=$(done_count chaos)
wait_until 120 done_at_least chaos $((n + 2)) || fail "the run made no progress after the restart"
kill -0 "$coordinator" 2>/dev/null || fail "the coordinator finished (or died) before it could be killed: $(tail -3 "$tmp/chaos1.log")"
kill -9 "$coordinator"; wait "$coordinator" 2>/dev/null
"$metapg" evolve --resume --out "$tmp/chaos" --store "$uri&experiment=chaos" --workers 0 >"$tmp/chaos2.log" 2>&1 \
  || fail "resumed coordinator exited $?: $(tail -3 "$tmp/chaos2.log")"
for w in b2 b4 b5; do
  eval "p=\$pid_$w"
  wait_until 30 bash -c "! kill -0 $p 2>/dev/null" || fail "worker $w did not exit after the experiment finished"
done

cmp -s "$tmp/chaos/pareto.csv" "$tmp/ref/pareto.csv" || fail "the run through faults ended with another Pareto set"
"$metapg" store copy "$uri&experiment=chaos" "$tmp/chaos.db" >/dev/null || fail "store copy of the chaos run failed"
[ "$(dump "$tmp/chaos.db")" = "$ref" ] || fail "the run through faults stored other evaluations (one lost or repeated)"
[ "$(sql "select count(*) from chaos.evaluations")" = "$(sql "select count(*) from three.evaluations")" ] \
  || fail "the run through faults holds another number of evaluations"
[ -n "$frozen" ] && [ "$(sql "select last_error from chaos.jobs where id = $frozen")" = "lease expired (worker b2)" ] \
  || fail "the frozen worker's job $frozen was not requeued by its lease: $(sql "select state, attempts, last_error from chaos.jobs where id = '$frozen'")"
[ "$(sql "select count(*) from chaos.jobs where state <> 'done'")" = 0 ] || fail "jobs left undone"
[ "$(sql "select count(*) from chaos.evaluations where host = '' or isa = ''")" = 0 ] \
  || fail "evaluations without their host and ISA"
echo "faults (kill -9 of a worker and of the coordinator, SIGTERM, SIGSTOP past the lease, a server restart): same Pareto set and evaluations"

if [ $failures -eq 0 ]; then echo "cluster_test: all checks passed"; fi
exit $failures
