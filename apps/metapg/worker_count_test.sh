#!/usr/bin/env bash
# Issue 26: results never depend on the worker count, and a failure is never shown as a score.
# On a MuJoCo task (Cartpole, tiny networks and 50-step episodes): evolve, tune and transfer
# give the same results with 1 and 2 workers, under a memory limit that a lone job's threads
# pass in memory though not in address space (testdata/tiny_cartpole.toml); evaluations that
# fail (a limit of 1 MB) are shown as failed in tune, transfer, evolve, show, show --tables and
# report, which end with exit 4 and one line saying so (evolve and report after writing their
# files); MuJoCo prints nothing and leaves no MUJOCO_LOG.TXT.
# Run as `worker_count_test.sh path/to/metapg`.
set -u
metapg="$1"
here="$(cd "$(dirname "$0")" && pwd)"
config="$here/testdata/tiny_cartpole.toml"
pendulum="$here/testdata/tiny_evolution.toml"
space="$here/testdata/tiny_tune_space.toml"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp" || exit 1  # MuJoCo's default handlers would write MUJOCO_LOG.TXT here
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

dump() { python3 "$here/testdata/dump_evaluations.py" "$1/experiment.db"; }
without_seconds() {  # a JSON file without its timings, keys sorted
  python3 -c "
import json, sys
def strip(x):
    if isinstance(x, dict):
        return {k: strip(v) for k, v in x.items() if 'seconds' not in k}
    if isinstance(x, list):
        return [strip(v) for v in x]
    return x
print(json.dumps(strip(json.load(open(sys.argv[1]))), sort_keys=True))" "$1"
}
failed_jobs() {
  python3 -c "import sqlite3,sys; print(sqlite3.connect(sys.argv[1]).execute(\"select count(*) from jobs where state='failed'\").fetchone()[0])" "$1/experiment.db"
}

# evolve on Cartpole: a lone job (the warm start, the end of a generation) trains its seeds on
# 2 threads with 2 workers and on 1 with 1
for w in 1 2; do
  "$metapg" evolve "$config" --out "$tmp/evolve$w" --workers $w >"$tmp/evolve$w.log" 2>&1 \
    || fail "evolve with $w worker(s) exited $?: $(tail -3 "$tmp/evolve$w.log")"
  [ "$(failed_jobs "$tmp/evolve$w")" = 0 ] || fail "evolve with $w worker(s) failed jobs"
done
[ "$(dump "$tmp/evolve1")" = "$(dump "$tmp/evolve2")" ] || fail "evolve: 1 and 2 workers stored different results"
cmp -s "$tmp/evolve1/pareto.csv" "$tmp/evolve2/pareto.csv" || fail "evolve: 1 and 2 workers gave different Pareto sets"

# tune on Cartpole, a halving schedule over 6 configurations
for w in 1 2; do
  "$metapg" tune --config "$config" --space "$space" --out "$tmp/tune$w" --workers $w \
    >"$tmp/tune$w.log" 2>&1 || fail "tune with $w worker(s) exited $?: $(tail -3 "$tmp/tune$w.log")"
done
[ "$(dump "$tmp/tune1")" = "$(dump "$tmp/tune2")" ] || fail "tune: 1 and 2 workers stored different results"
[ "$(without_seconds "$tmp/tune1/tune.json")" = "$(without_seconds "$tmp/tune2/tune.json")" ] \
  || fail "tune: 1 and 2 workers gave different results"

# the issue's transfer, Pendulum's winners and SAC tuned on Cartpole
"$metapg" evolve "$pendulum" --out "$tmp/pendulum" --workers 2 >"$tmp/pendulum.log" 2>&1 \
  || fail "pendulum evolve exited $?: $(tail -3 "$tmp/pendulum.log")"
for w in 1 2; do
  "$metapg" transfer "$tmp/pendulum" --config "$config" --space "$space" --out "$tmp/transfer$w" \
    --workers $w >"$tmp/transfer$w.log" 2>&1 \
    || fail "transfer with $w worker(s) exited $?: $(tail -3 "$tmp/transfer$w.log")"
done
for f in transfer.md transfer.csv transfer.json; do
  cmp -s "$tmp/transfer1/$f" "$tmp/transfer2/$f" || fail "transfer: 1 and 2 workers wrote different $f"
done
grep -q "| SAC (tuned) | [0-9]" "$tmp/transfer2/transfer.md" || fail "no scores in $(cat "$tmp/transfer2/transfer.md")"
grep -q "failed" "$tmp/transfer2/transfer.md" && fail "a transfer cell failed: $(cat "$tmp/transfer2/transfer.md")"
echo "evolve, tune and transfer: the same results with 1 and 2 workers"

# failures: a memory limit of 1 MB fails every evaluation with its reason
sed 's/^memory_limit_mb = .*/memory_limit_mb = 1/' "$config" >"$tmp/oom.toml"
"$metapg" tune --config "$tmp/oom.toml" --space "$space" --out "$tmp/tune_oom" --workers 2 \
  >"$tmp/tune_oom.out" 2>"$tmp/tune_oom.err"
rc=$?
[ $rc -eq 4 ] || fail "tune with failed trials exited $rc, expected 4: $(tail -3 "$tmp/tune_oom.err")"
last=$(tail -1 "$tmp/tune_oom.err")
grep -Eq "^error: tune $tmp/tune_oom: [0-9]+ of [0-9]+ evaluations failed; the first, trial #0 at rung 0: out of memory \(limit [0-9]+ MB, resident [0-9]+ MB\)$" <<<"$last" \
  || fail "tune's last line: $last"
grep -q "meta-validation failed: out of memory" "$tmp/tune_oom.out" || fail "tune printed no failed validation"
grep -q "meta-validation f_perf" "$tmp/tune_oom.out" && fail "tune printed a failed validation's score"
"$metapg" show "$tmp/tune_oom" >"$tmp/show_tune.out" 2>"$tmp/show_tune.err"
rc=$?
[ $rc -eq 4 ] || fail "show of a tune with failures exited $rc"
[ "$(grep -c ' no score  *failed  ' "$tmp/show_tune.out")" = 6 ] \
  || fail "show does not mark the 6 failed trials: $(cat "$tmp/show_tune.out")"

"$metapg" transfer "$tmp/pendulum" --config "$tmp/oom.toml" --space "$space" --no-sac \
  --out "$tmp/transfer_oom" --workers 2 >"$tmp/transfer_oom.out" 2>"$tmp/transfer_oom.err"
rc=$?
[ $rc -eq 4 ] || fail "transfer with failed cells exited $rc, expected 4"
[ "$(wc -l <"$tmp/transfer_oom.err")" = 1 ] || fail "transfer's stderr: $(cat "$tmp/transfer_oom.err")"
grep -q "^error: transfer table $tmp/transfer_oom/transfer.md: [0-9]* of [0-9]* evaluations failed; the first, pendulum_v1 .*best performance: out of memory (limit" \
  "$tmp/transfer_oom.err" || fail "transfer's line: $(cat "$tmp/transfer_oom.err")"
grep -q "| failed | failed | failed | failed |" "$tmp/transfer_oom/transfer.md" \
  || fail "no failed cells: $(cat "$tmp/transfer_oom/transfer.md")"
grep -q "^Failed: [0-9]* of [0-9]* evaluations failed; the first, " "$tmp/transfer_oom/transfer.md" \
  || fail "no failures note in transfer.md"
grep -q "0\.000 ± 0\.000" "$tmp/transfer_oom/transfer.md" && fail "a failure shown as a score"
python3 -c "
import json, sys
row = json.load(open(sys.argv[1]))['rows'][0]['best_performance']
assert row['status'] == 'failed' and row['f_perf'] is None and 'out of memory' in row['reason'], row" \
  "$tmp/transfer_oom/transfer.json" || fail "transfer.json gives a failed cell a score"

sed 's/^memory_limit_mb = .*/memory_limit_mb = 1/' "$pendulum" >"$tmp/pendulum_oom.toml"
"$metapg" evolve "$tmp/pendulum_oom.toml" --out "$tmp/evolve_oom" --workers 2 >"$tmp/evolve_oom.out" 2>"$tmp/evolve_oom.err"
rc=$?
# the run finishes and writes every file, then says in one line that its validations failed
[ $rc -eq 4 ] || fail "evolve with failed validations exited $rc, expected 4: $(tail -3 "$tmp/evolve_oom.err")"
oom_line="[0-9]+ of [0-9]+ evaluations failed; the first, rank 1 \([0-9a-f]+\): out of memory \(limit [0-9]+ MB, resident [0-9]+ MB\)$"
grep -Eq "^error: evolve $tmp/evolve_oom: $oom_line" <<<"$(tail -1 "$tmp/evolve_oom.err")" \
  || fail "evolve's last line: $(tail -1 "$tmp/evolve_oom.err")"
for f in pareto.csv pareto.json report.html; do
  [ -s "$tmp/evolve_oom/$f" ] || fail "evolve with failed validations wrote no $f"
done
grep -q "^Failed: " "$tmp/evolve_oom.out" || fail "evolve's table has no failures note: $(tail -8 "$tmp/evolve_oom.out")"
python3 -c "
import csv, json, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert rows and all(r['valid_status'] == 'failed' and r['valid_perf'] == '' and r['train_perf'] == '' for r in rows), rows
for e in json.load(open(sys.argv[2])):
    v = e['validation']
    assert v['status'] == 'failed' and v['perf'] is None and 'out of memory' in v['reason'], v" \
  "$tmp/evolve_oom/pareto.csv" "$tmp/evolve_oom/pareto.json" || fail "pareto.csv/json give a failed validation a score"
"$metapg" show "$tmp/evolve_oom" >"$tmp/show_oom.out" 2>"$tmp/show_oom.err"
rc=$?
[ $rc -eq 4 ] || fail "show of failed validations exited $rc, expected 4"
[ "$(wc -l <"$tmp/show_oom.err")" = 1 ] || fail "show's stderr: $(cat "$tmp/show_oom.err")"
grep -Eq "^error: $tmp/evolve_oom: $oom_line" "$tmp/show_oom.err" || fail "show's line: $(cat "$tmp/show_oom.err")"
grep -Eq "^1 .* failed +failed +failed +failed +<- warm start" "$tmp/show_oom.out" \
  || fail "show does not mark the failed warm start: $(cat "$tmp/show_oom.out")"
grep -q "0\.000 (" "$tmp/show_oom.out" && fail "show printed a failure as a score: $(cat "$tmp/show_oom.out")"
"$metapg" report "$tmp/evolve_oom" >"$tmp/report_oom.out" 2>"$tmp/report_oom.err"
rc=$?
[ $rc -eq 4 ] || fail "report with failed cells exited $rc, expected 4: $(cat "$tmp/report_oom.err")"
[ "$(wc -l <"$tmp/report_oom.err")" = 1 ] || fail "report's stderr: $(cat "$tmp/report_oom.err")"
grep -q "^error: report $tmp/evolve_oom/report.html: [0-9]* of [0-9]* evaluations failed; the first, " \
  "$tmp/report_oom.err" || fail "report's line: $(cat "$tmp/report_oom.err")"
grep -q "^wrote $tmp/evolve_oom/report.html$" "$tmp/report_oom.out" || fail "report: $(cat "$tmp/report_oom.out")"
grep -q '<p class="note failed">' "$tmp/evolve_oom/report.html" || fail "the report has no failures note"
"$metapg" show "$tmp/evolve_oom" --tables >"$tmp/tables_oom.out" 2>"$tmp/tables_oom.err"
rc=$?
[ $rc -eq 4 ] || fail "show --tables with failed cells exited $rc: $(cat "$tmp/tables_oom.err")"
grep -q "| warm-start SAC.* | failed | failed |" "$tmp/tables_oom.out" \
  || fail "show --tables: $(cat "$tmp/tables_oom.out")"
grep -q "^error: $tmp/evolve_oom --tables: " "$tmp/tables_oom.err" || fail "show --tables' line"

# MuJoCo's own handlers never ran: nothing raw on the terminal, no log file
[ -e "$tmp/MUJOCO_LOG.TXT" ] && fail "MUJOCO_LOG.TXT written into the working directory"
grep -l "Press Enter to exit\|^ERROR: " "$tmp"/*.log "$tmp"/*.out "$tmp"/*.err 2>/dev/null \
  && fail "MuJoCo's raw messages reached the terminal"

if [ $failures -eq 0 ]; then echo "worker_count_test: all checks passed"; fi
exit $failures
