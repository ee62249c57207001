#!/usr/bin/env bash
# End-to-end checks of `metapg tune` on the Table 7 grid at test size (tiny networks, 4
# episodes of 50 steps): the same result with 1 and 2 workers, kill -9 of the coordinator and
# resume with nothing lost or repeated, a halving schedule, errors that name the file and
# field, and the tables of show and transfer. Run as `tune_test.sh path/to/metapg`.
set -u
metapg="$1"
here="$(cd "$(dirname "$0")" && pwd)"
source "$here/testdata/process_waits.sh"
config="$here/testdata/tiny_evolution.toml"
space="$here/testdata/tiny_tune_space.toml"
tmp=$(mktemp -d)
trap 'pkill -9 -f "$tmp" 2>/dev/null; rm -rf "$tmp"' EXIT  # no run of this test outlives it
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

# evaluations of a store without timings, one line per (trial key, phase)
dump() { python3 "$here/testdata/dump_evaluations.py" "$1/experiment.db"; }
count() {  # dir, sql
  python3 -c "import sqlite3,sys; print(sqlite3.connect(sys.argv[1]).execute(sys.argv[2]).fetchone()[0])" "$1/experiment.db" "$2" 2>/dev/null || echo 0
}
done_count() { count "$1" "select count(*) from jobs where state='done'"; }
# tune.json without timings
result() {
  python3 -c "
import json, sys
d = json.load(open(sys.argv[1]))
def strip(x):
    if isinstance(x, dict):
        return {k: strip(v) for k, v in x.items() if k != 'seconds'}
    if isinstance(x, list):
        return [strip(v) for v in x]
    return x
print(json.dumps(strip(d), sort_keys=True))" "$1/tune.json"
}

# the Table 7 grid (the default): 324 trials, then the two winners on the validation seeds
"$metapg" tune --config "$config" --out "$tmp/two" --workers 2 >"$tmp/two.log" 2>&1 \
  || fail "2-worker tune exited $?: $(tail -5 "$tmp/two.log")"
[ "$(count "$tmp/two" "select count(*) from evaluations where phase='train'")" = 324 ] \
  || fail "the Table 7 grid did not train 324 configurations"
validations=$(count "$tmp/two" "select count(*) from evaluations where phase='validate'")
[ "$validations" -ge 1 ] && [ "$validations" -le 2 ] || fail "$validations validations, expected 1 or 2"
grep -q "^best performer: #" "$tmp/two.log" || fail "no best performer printed"
grep -q "^best generalizer: #" "$tmp/two.log" || fail "no best generalizer printed"
grep -q "meta-validation f_perf .* ± " "$tmp/two.log" || fail "no validation scores printed"
[ "$(wc -l <"$tmp/two/tune.csv")" = 325 ] || fail "tune.csv does not hold 324 rows"
[ "$("$metapg" show "$tmp/two" | grep -c ' ok  *learner.discount=')" = 324 ] \
  || fail "show does not print the 324 configurations"

"$metapg" tune --config "$config" --out "$tmp/one" --workers 1 >"$tmp/one.log" 2>&1 \
  || fail "1-worker tune exited $?"
[ "$(dump "$tmp/one")" = "$(dump "$tmp/two")" ] || fail "1 and 2 workers gave different stores"
[ "$(result "$tmp/one")" = "$(result "$tmp/two")" ] || fail "1 and 2 workers gave different results"
"$metapg" tune --config "$config" --out "$tmp/two" >/dev/null 2>&1 \
  && fail "a second tune into the same --out was not refused"

# kill -9 of the coordinator mid-run (its workers die with it), then resume
"$metapg" tune --config "$config" --out "$tmp/killed" --workers 2 >"$tmp/killed.log" 2>&1 &
pid=$!
# until 60 trials are done, however long a loaded machine takes: bounded by the run itself
while kill -0 $pid 2>/dev/null && [ "$(done_count "$tmp/killed")" -lt 60 ]; do sleep 0.1; done
kill -9 $pid; wait $pid 2>/dev/null
workers_gone "$tmp/killed" || fail "workers outlived their killed coordinator"
before=$(done_count "$tmp/killed")
[ "$before" -ge 60 ] && [ "$before" -lt 324 ] || fail "killed after $before trials, expected mid-grid"
"$metapg" show "$tmp/killed" | grep -q "not scored yet" || fail "show of an unfinished tune"
"$metapg" tune --resume --out "$tmp/killed" >"$tmp/resume.log" 2>&1 \
  || fail "resume exited $?: $(tail -5 "$tmp/resume.log")"
[ "$(dump "$tmp/killed")" = "$(dump "$tmp/two")" ] || fail "resumed store differs (a trial lost or repeated)"
[ "$(result "$tmp/killed")" = "$(result "$tmp/two")" ] || fail "resumed tune ended with another result"
[ "$(count "$tmp/killed" "select count(*) from jobs where attempts > 0")" = 0 ] \
  || fail "the kill cost a job an attempt"
echo "coordinator killed after $before trials; resumed to the same result"

# a resume with another space is refused, naming what changed
err=$("$metapg" tune --config "$config" --space "$space" --out "$tmp/killed" --resume 2>&1) \
  && fail "resume with another search space was not refused"
grep -q "search space" <<<"$err" || fail "refusal does not name the space: $err"

# successive halving: 6 configurations on 2 episodes x 1 seed, the best half at the full budget
"$metapg" tune --config "$config" --space "$space" --out "$tmp/halving" --workers 2 \
  >"$tmp/halving.log" 2>&1 || fail "halving tune exited $?: $(tail -5 "$tmp/halving.log")"
short=$(count "$tmp/halving" "select count(*) from graphs where json like '%\"episodes\":2,%'")
[ "$short" = 6 ] || fail "$short short-rung trials, expected 6"
full=$(count "$tmp/halving" "select count(*) from evaluations where phase='train'")
[ "$full" -gt 6 ] && [ "$full" -le 12 ] || fail "$full training trials with halving"

# halving schedules against the full grid: only the short rung trains, the cost is counted whole
sed 's/keep = 0.02/keep = 0.1/' "$here/testdata/table7_halving.toml" >"$tmp/keep10.toml"
"$metapg" halving "$tmp/two" --space "$here/testdata/table7_halving.toml" --space "$tmp/keep10.toml" \
  --out "$tmp/study" --workers 2 >"$tmp/study.log" 2>&1 || fail "halving exited $?: $(tail -5 "$tmp/study.log")"
[ "$(grep -c '^| 2 ep x 1 seed(s), keep ' "$tmp/study/halving.md")" = 2 ] || fail "no halving rows"
grep -q "^Same best performer in [0-2] of 2 schedules" "$tmp/study/halving.md" || fail "no halving summary"
[ "$(count "$tmp/study" "select count(*) from evaluations where phase='train'")" = 648 ] \
  || fail "the study trained more than the 324 short trials"
python3 -c "
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert all(0 < float(r['seed_episodes_fraction']) < 1 for r in rows), rows" "$tmp/study/halving.csv" \
  || fail "halving costs are not a fraction of the grid's"

# bad input: one line naming the file, line and field; nothing left behind
printf '[grid]\n"learner.bach" = [32]\n' >"$tmp/typo.toml"
err=$("$metapg" tune --config "$config" --space "$tmp/typo.toml" --out "$tmp/typo" 2>&1); rc=$?
[ $rc -eq 2 ] || fail "a space with an unknown key: exit $rc, expected 2"
grep -q "typo.toml:2:1: grid.learner.bach: not a training setting" <<<"$err" || fail "space error: $err"
[ -e "$tmp/typo" ] && fail "a rejected space left an output directory behind"
err=$("$metapg" tune --config "$config" --algorithm "$tmp/none.json" --out "$tmp/x" 2>&1); rc=$?
[ $rc -eq 2 ] && grep -q "none.json: not an algorithm" <<<"$err" || fail "unknown algorithm: $rc $err"

# an evolution run: show --tables with tuned SAC, and transfer of its winners
"$metapg" evolve "$config" --out "$tmp/run" --workers 2 >"$tmp/run.log" 2>&1 || fail "evolve exited $?"
"$metapg" show "$tmp/run" --tables --tune "$tmp/two" --csv "$tmp/table.csv" >"$tmp/tables.md" 2>&1 \
  || fail "show --tables exited $?: $(cat "$tmp/tables.md")"
grep -q "| warm-start SAC" "$tmp/tables.md" || fail "no warm-start row: $(cat "$tmp/tables.md")"
grep -q "| SAC HPT Perf | 0\.[0-9]* ± 0\.[0-9]* |" "$tmp/tables.md" || fail "no tuned SAC row"
grep -q "| Pareto 1" "$tmp/tables.md" || fail "no Pareto row"
head -1 "$tmp/table.csv" | grep -q "^algorithm,f_perf_mean,f_perf_sem" || fail "no CSV table"
"$metapg" tune --config "$config" --space "$space" --algorithm "$tmp/run@perf" --out "$tmp/bp" \
  >"$tmp/bp.log" 2>&1 || fail "tuning a run's best performer exited $?: $(tail -3 "$tmp/bp.log")"
"$metapg" transfer "$tmp/run" --env cartpole_swingup --set env.episode_length=50 \
  --set train.episodes=2 --set train.min_replay=64 --set learner.batch=16 --set agent.hidden=8,8 \
  --set eval.episodes=1 --set seeds=0,1 --space "$space" --out "$tmp/transfer" --workers 2 \
  >"$tmp/transfer.log" 2>&1 || fail "transfer exited $?: $(tail -5 "$tmp/transfer.log")"
grep -q "Evaluation and tuning environment: cartpole_swingup" "$tmp/transfer/transfer.md" \
  || fail "no transfer table"
grep -q "| SAC (tuned) | " "$tmp/transfer/transfer.md" || fail "no tuned SAC row in transfer"
grep -q "| pendulum_v1 Perf" "$tmp/transfer/transfer.md" || fail "no best-performer row in transfer"
python3 -c "import json,sys; d=json.load(open(sys.argv[1])); assert d['env']=='cartpole_swingup' and len(d['rows'])>=2" \
  "$tmp/transfer/transfer.json" || fail "transfer.json"
# rerunning the transfer resumes every tune and trains nothing new
before=$(cat "$tmp"/transfer/*/tune.csv | md5sum)
"$metapg" transfer "$tmp/run" --env cartpole_swingup --set env.episode_length=50 \
  --set train.episodes=2 --set train.min_replay=64 --set learner.batch=16 --set agent.hidden=8,8 \
  --set eval.episodes=1 --set seeds=0,1 --space "$space" --out "$tmp/transfer" --workers 2 \
  >"$tmp/transfer2.log" 2>&1 || fail "transfer rerun exited $?"
[ "$(cat "$tmp"/transfer/*/tune.csv | md5sum)" = "$before" ] || fail "a transfer rerun changed a tune"

# a plan that lists the runs and the targets: one table per target under --out
printf 'runs = ["%s"]\nsac = false\n[[target]]\nenv = "pendulum_v1"\nspace = "%s"\nname = "pend"\n' \
  "$tmp/run" "$space" >"$tmp/plan.toml"
"$metapg" transfer --plan "$tmp/plan.toml" --out "$tmp/plan" --set env.episode_length=50 \
  --set train.episodes=2 --set train.min_replay=64 --set learner.batch=16 --set agent.hidden=8,8 \
  --set eval.episodes=1 --set seeds=0,1 --workers 2 >"$tmp/plan.log" 2>&1 \
  || fail "transfer --plan exited $?: $(tail -5 "$tmp/plan.log")"
grep -q "Evaluation and tuning environment: pendulum_v1" "$tmp/plan/pend/transfer.md" || fail "no plan table"
grep -q "SAC (tuned)" "$tmp/plan/pend/transfer.md" && fail "sac = false still tuned SAC"
printf 'runs = ["%s"]\n[[target]]\nenvv = "walker_walk"\n' "$tmp/run" >"$tmp/badplan.toml"
err=$("$metapg" transfer --plan "$tmp/badplan.toml" --out "$tmp/badplan" 2>&1); rc=$?
[ $rc -eq 2 ] && grep -q "badplan.toml:3:1: target\[0\].envv: unknown key" <<<"$err" \
  || fail "a bad plan: exit $rc: $err"

if [ $failures -eq 0 ]; then echo "tune_test: all checks passed"; fi
exit $failures
