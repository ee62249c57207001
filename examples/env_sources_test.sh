#!/usr/bin/env bash
# The examples of docs/ENVIRONMENTS.md "Your own task" train as the built-in task they port:
# `metapg train` on the Pendulum plugin and on the Python Pendulum gives the built-in
# pendulum_v1's fitness, to the digit, on the same seeds, and the Python CartPole (discrete,
# terminating) cartpole_v1's; a tiny evolution runs on each end to
# end; PYTHONPATH is honoured; a bad source is refused at start with one line, before the
# store is made; a hang in Python is stopped by the job's time limit; and a worker running a
# Python env exits cleanly on SIGTERM.
# Run as `env_sources_test.sh path/to/metapg path/to/pendulum_plugin.so`.
set -u
metapg="$1"
plugin="$2"
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/.." && pwd)"
source "$root/apps/metapg/testdata/process_waits.sh"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

settings=(--preset quick --seeds 0,1 --set train.episodes=3 --set train.min_replay=200
          --set eval.episodes=2 --set env.episode_length=200 --set early_stop.enabled=false)

# the fitness and each seed's scores of a result file, one line
scores() {
  python3 -c "import json,sys; r=json.load(open(sys.argv[1])); print(json.dumps([r['fitness'], r['seeds']], sort_keys=True))" "$1" 2>/dev/null \
    | sed 's/"train_seconds": [0-9.e+-]*//g; s/"eval_seconds": [0-9.e+-]*//g'
}

train() {  # name env
  "$metapg" train --env "$2" "${settings[@]}" --threads 1 --json "$tmp/$1.json" >"$tmp/$1.log" 2>&1 ||
    fail "metapg train --env $2 exited $?: $(tail -3 "$tmp/$1.log")"
}

sweep=0.1,0.2,0.4,0.5,0.75,*1,1.5,2,3,5,7.5,10
python="python:pendulum:PendulumEnv sys_path=$root/examples/python_pendulum mass=$sweep length=$sweep return_bounds=-2000,0 terminates=0"

train builtin pendulum_v1
train plugin "plugin:$plugin"
train python "$python"
[ -n "$(scores "$tmp/builtin.json")" ] || fail "no scores from the built-in run"
[ "$(scores "$tmp/builtin.json")" = "$(scores "$tmp/plugin.json")" ] ||
  fail "the plugin's fitness differs from pendulum_v1's: $(scores "$tmp/plugin.json") vs $(scores "$tmp/builtin.json")"
[ "$(scores "$tmp/builtin.json")" = "$(scores "$tmp/python.json")" ] ||
  fail "the Python env's fitness differs from pendulum_v1's: $(scores "$tmp/python.json") vs $(scores "$tmp/builtin.json")"

# discrete actions and terminations: the Python CartPole trains as cartpole_v1 does, with
# cartpole_v1's sweeps written out (LogSymmetricSweep's values, to the double)
pl=0.125,0.25,0.3333333333333333,*0.5,0.75,1,2
cm=0.25,0.5,0.6666666666666666,*1,1.5,2,4
cartpole="python:cartpole:CartPoleEnv sys_path=$root/examples/python_cartpole length=$pl masscart=$cm return_bounds=0,500"
discrete=(--graph sac_discrete --preset quick --seeds 0,1 --threads 1 --set train.episodes=5
          --set train.min_replay=100 --set eval.episodes=2 --set early_stop.enabled=false)
"$metapg" train --env cartpole_v1 "${discrete[@]}" --json "$tmp/cartpole_builtin.json" >"$tmp/cb.log" 2>&1 ||
  fail "train on cartpole_v1 exited $?: $(tail -3 "$tmp/cb.log")"
"$metapg" train --env "$cartpole" "${discrete[@]}" --json "$tmp/cartpole_python.json" >"$tmp/cp.log" 2>&1 ||
  fail "train on the Python CartPole exited $?: $(tail -3 "$tmp/cp.log")"
# the sweeps' names differ (Gymnasium's length and masscart): compare without them
unnamed() { scores "$1" | sed -E 's/"(name|param)": "[^"]*"//g'; }
[ -n "$(unnamed "$tmp/cartpole_builtin.json")" ] &&
  [ "$(unnamed "$tmp/cartpole_builtin.json")" = "$(unnamed "$tmp/cartpole_python.json")" ] ||
  fail "the Python CartPole's fitness differs from cartpole_v1's"

# an exception in step fails that seed's training with the traceback's last line in its
# result, and the run goes on to score the candidate
"$metapg" train --env "python:python_envs:counter sys_path=$root/metapg/env/testdata fail_at=5 scale=1,*2 terminates=0" \
  --preset quick --seeds 0,1 --threads 1 --set train.episodes=3 --set train.min_replay=10 --set eval.episodes=1 \
  --json "$tmp/raises.json" >"$tmp/raises.log" 2>&1 || fail "train on a raising env exited $?: $(tail -3 "$tmp/raises.log")"
reason=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['seeds'][1]['reason'])" "$tmp/raises.json" 2>&1)
echo "$reason" | grep -q "env_error (.*step: ZeroDivisionError: the counter broke at step 5)" ||
  fail "the raising env's reason: $reason"

# two seeds on two threads share the interpreter (the GIL) and give the same results
"$metapg" train --env "$python" "${settings[@]}" --threads 2 --json "$tmp/python2.json" >"$tmp/python2.log" 2>&1 ||
  fail "metapg train --threads 2 on the Python env exited $?: $(tail -3 "$tmp/python2.log")"
[ "$(scores "$tmp/python.json")" = "$(scores "$tmp/python2.json")" ] ||
  fail "the Python env gives other results on two threads"

# env list NAME shows what metapg read: spaces, time limit, bounds (reward_range x 200), sweeps
listed=$("$metapg" env list "python:pendulum:PendulumEnv sys_path=$root/examples/python_pendulum mass=0.5,*1,2" 2>&1)
echo "$listed" | grep -q "obs 3, actions continuous 1, 200 steps of 0.05 s, terminates, returns \[-3254.72, 0\]" &&
  echo "$listed" | grep -q "sweep mass over mass: 3 values from 0.5 to 2" || fail "env list of the Python env: $listed"

# PYTHONPATH finds the module as it would for python3
returns() { grep '^episode' "$1"; }
"$metapg" env rollout pendulum_v1 --policy random --episodes 2 >"$tmp/rollout_builtin.log" 2>&1
PYTHONPATH="$root/examples/python_pendulum" "$metapg" env rollout "python:pendulum:PendulumEnv" \
  --policy random --episodes 2 >"$tmp/rollout_python.log" 2>&1 || fail "rollout through PYTHONPATH exited $?: $(tail -2 "$tmp/rollout_python.log")"
[ -n "$(returns "$tmp/rollout_builtin.log")" ] && [ "$(returns "$tmp/rollout_builtin.log")" = "$(returns "$tmp/rollout_python.log")" ] ||
  fail "rollout through PYTHONPATH: $(returns "$tmp/rollout_python.log") vs $(returns "$tmp/rollout_builtin.log")"

# a tiny evolution on each, through the coordinator and two workers
for kind in plugin python; do
  if [ $kind = plugin ]; then name="plugin:$plugin"; else name="$python"; fi
  sed "s|^env = .*|env = \"$name\"|" "$root/apps/metapg/testdata/tiny_evolution.toml" >"$tmp/tiny_$kind.toml"
  "$metapg" evolve "$tmp/tiny_$kind.toml" --out "$tmp/evolve_$kind" >"$tmp/evolve_$kind.log" 2>&1 ||
    fail "evolve on the $kind env exited $?: $(tail -3 "$tmp/evolve_$kind.log")"
  grep -q "failed 0" "$tmp/evolve_$kind.log" || fail "evolve on the $kind env had failed evaluations"
  [ -f "$tmp/evolve_$kind/pareto.json" ] || fail "evolve on the $kind env wrote no pareto.json"
done
cp "$tmp/tiny_plugin.toml" "$tmp/tiny.toml"

# a bad plugin is refused at start with one line, before any store is made
out=$("$metapg" evolve <(sed "s|^env = .*|env = \"plugin:$tmp/missing.so\"|" "$tmp/tiny.toml") --out "$tmp/bad" 2>&1)
rc=$?
[ "$rc" -ne 0 ] || fail "evolve on a missing plugin exited 0"
echo "$out" | grep -q "missing.so' does not exist" || fail "missing plugin message: $out"
[ ! -e "$tmp/bad" ] || fail "evolve on a missing plugin created its --out folder"
out=$("$metapg" evolve <(sed "s|^env = .*|env = \"python:no_such_module:make\"|" "$tmp/tiny.toml") --out "$tmp/bad" 2>&1)
rc=$?
[ "$rc" -ne 0 ] || fail "evolve on a missing module exited 0"
[ "$(echo "$out" | wc -l)" -eq 1 ] && echo "$out" | grep -q "cannot import module 'no_such_module'" ||
  fail "missing module message: $out"
[ ! -e "$tmp/bad" ] || fail "evolve on a missing module created its --out folder"

# a hang in the user's step is caught by the job's time limit: the evaluation fails with the
# reason, the run ends, and no worker is left behind
sed -e "s|^env = .*|env = \"python:python_envs:Sleeper sys_path=$root/metapg/env/testdata terminates=0 scale=1,*2\"|" \
  -e 's|^evaluation_timeout_seconds = .*|evaluation_timeout_seconds = 3|' -e 's|^max_attempts = .*|max_attempts = 1|' \
  -e 's|^generations = .*|generations = 0|' -e 's|^"env.episode_length" = .*|"env.episode_length" = 10|' \
  -e 's|^"train.min_replay" = .*|"train.min_replay" = 16|' "$root/apps/metapg/testdata/tiny_evolution.toml" >"$tmp/hang.toml"
"$metapg" evolve "$tmp/hang.toml" --out "$tmp/hang" >"$tmp/hang.log" 2>&1
rc=$?
[ "$rc" -ne 0 ] || fail "evolve on a hanging env exited 0"
grep -q "evaluation exceeded the time limit of 3 s; worker killed" "$tmp/hang.log" ||
  fail "a hanging env was not stopped by the time limit: $(tail -2 "$tmp/hang.log")"
workers_gone "$tmp/hang" || fail "a worker of the hanging run is still alive"

# SIGTERM: a worker of its own (as a cluster runs one) holding a job on the Python env gives
# the job back and exits 0, with the interpreter loaded; the coordinator is ours to stop.
sed -e "s|^env = .*|env = \"$python\"|" -e 's|^"train.episodes" = .*|"train.episodes" = 400|' \
  -e 's|^count = .*|count = 0|' "$root/apps/metapg/testdata/tiny_evolution.toml" >"$tmp/slow.toml"
"$metapg" evolve "$tmp/slow.toml" --out "$tmp/slow" --workers 0 >"$tmp/slow.log" 2>&1 &
coordinator=$!
held() {
  python3 -c "import sqlite3,sys; print(sqlite3.connect(sys.argv[1]).execute(\"select count(*) from jobs where state='running' and lease_owner='w1'\").fetchone()[0])" "$tmp/slow/experiment.db" 2>/dev/null
}
for _ in $(seq 1 300); do [ -f "$tmp/slow/experiment.db" ] && break; sleep 0.1; done
"$metapg" worker --store "$tmp/slow/experiment.db" --name w1 >"$tmp/w1.log" 2>&1 &
worker=$!
holds=0
for _ in $(seq 1 600); do [ "$(held)" = 1 ] && { holds=1; break; }; sleep 0.1; done
[ $holds = 1 ] || fail "the worker never held a job: $(tail -3 "$tmp/w1.log")"
kill -TERM "$worker"
gone=0
for _ in $(seq 1 300); do kill -0 "$worker" 2>/dev/null || { gone=1; break; }; sleep 0.1; done
if [ $gone = 1 ]; then
  wait "$worker"; rc=$?
  [ $rc -eq 0 ] || fail "the worker exited $rc on SIGTERM: $(tail -3 "$tmp/w1.log")"
  grep -q "stopped by a signal, gave job [0-9]* back" "$tmp/w1.log" || fail "the worker gave no job back: $(cat "$tmp/w1.log")"
  echo "SIGTERM: $(tail -1 "$tmp/w1.log")"
else
  fail "the worker with a Python env did not exit within 30 s of SIGTERM"
  kill -9 "$worker" 2>/dev/null
fi
kill -9 "$coordinator" 2>/dev/null
wait "$coordinator" 2>/dev/null

[ "$failures" -eq 0 ] && echo "env_sources_test: all passed"
exit "$failures"
