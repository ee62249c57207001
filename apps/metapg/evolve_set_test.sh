#!/usr/bin/env bash
# `metapg evolve --set KEY=VALUE` and the refusals at start: run as
# `evolve_set_test.sh path/to/metapg`.
# - The precision refusal's advice (--set engine.precision=f32) works for evolve: the same
#   config with it passes the check, trains, and stores the override.
# - A resume gives the same file and --set, or none; a difference is refused, naming the key.
# - A training that never leaves the replay warm-up is refused at start, naming both keys,
#   by evolve and by tune; a tune grid some of whose configurations learn only warns, and so
#   does train.
set -u
metapg="$1"
here="$(cd "$(dirname "$0")" && pwd)"
tiny="$here/testdata/tiny_evolution.toml"
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# the tiny run in bf16: refused without AMX (the pin makes every CPU one without it)
sed 's/^\[training\]$/[training]\n"engine.precision" = "bf16"/' "$tiny" >"$tmp/bf16.toml"
grep -q '"engine.precision" = "bf16"' "$tmp/bf16.toml" || fail "could not write the bf16 config"
export ONEDNN_MAX_CPU_ISA=AVX512_CORE

err=$("$metapg" evolve "$tmp/bf16.toml" --out "$tmp/run" --workers 1 2>&1)
rc=$?
[ $rc -eq 2 ] || fail "bf16 without AMX: exit $rc, expected 2 ($err)"
grep -q -- '--set engine.precision=f32 with evolve' <<<"$err" || fail "no advice: '$err'"
[ -e "$tmp/run" ] && fail "the refused evolve left $tmp/run behind"

# the advice, followed
"$metapg" evolve "$tmp/bf16.toml" --out "$tmp/run" --workers 1 \
  --set engine.precision=f32 --set learner.batch=32 >"$tmp/run.log" 2>&1 ||
  fail "evolve with --set engine.precision=f32 exited $?: $(tail -5 "$tmp/run.log")"
grep -q "^starting $tmp/bf16.toml --set engine.precision=f32 --set learner.batch=32 -> " \
  "$tmp/run.log" || fail "the start line does not name the overrides: $(head -2 "$tmp/run.log")"
grep -q '^wrote .*pareto.json' "$tmp/run.log" || fail "the run did not finish: $(tail -3 "$tmp/run.log")"
[ "$(grep -c '^report: ' "$tmp/run.log")" -eq 1 ] || fail "the report line is not printed once"
python3 -c "import sqlite3,sys; print(sqlite3.connect(sys.argv[1]).execute(\"select value from meta where key='config'\").fetchone()[0])" \
  "$tmp/run/experiment.db" >"$tmp/stored.toml" || fail "no config in the store"
for stored in "$tmp/run/config.toml" "$tmp/stored.toml"; do
  grep -q '^"engine.precision" = "f32"$' "$stored" || fail "the stored config is not in f32"
  grep -q '^"learner.batch" = 32$' "$stored" || fail "the stored config lacks learner.batch = 32"
done

# resumes: the same file and --set, or --set alone equal to the stored config, or nothing
"$metapg" evolve "$tmp/bf16.toml" --resume --out "$tmp/run" --workers 1 \
  --set engine.precision=f32 --set learner.batch=32 >"$tmp/resume.log" 2>&1 ||
  fail "resume with the same file and --set exited $?: $(tail -3 "$tmp/resume.log")"
"$metapg" evolve --resume --out "$tmp/run" --workers 1 --set learner.batch=32 \
  >"$tmp/resume.log" 2>&1 || fail "resume with an equal --set exited $?: $(tail -3 "$tmp/resume.log")"
"$metapg" evolve --resume --out "$tmp/run" --workers 1 >"$tmp/resume.log" 2>&1 ||
  fail "resume without a config exited $?: $(tail -3 "$tmp/resume.log")"
grep -q "^resuming $tmp/bf16.toml --set engine.precision=f32 --set learner.batch=32 -> " \
  "$tmp/resume.log" || fail "the resume does not say where the config came from"
# ... and the refusals, naming the key
err=$("$metapg" evolve "$tmp/bf16.toml" --resume --out "$tmp/run" --workers 1 \
  --set engine.precision=f32 2>&1)
rc=$?
[ $rc -eq 2 ] || fail "resume without one of the --set: exit $rc, expected 2"
grep -q 'training.learner.batch: 32 -> 16' <<<"$err" || fail "the refusal does not name the key: '$err'"
grep -q "it was started from $tmp/bf16.toml --set engine.precision=f32 --set learner.batch=32" \
  <<<"$err" || fail "the refusal does not say how it was started: '$err'"
err=$("$metapg" evolve --resume --out "$tmp/run" --set agent.tau=0.01 2>&1)
rc=$?
[ $rc -eq 2 ] || fail "resume with a new --set: exit $rc, expected 2"
grep -q 'training.agent.tau: 0.005 -> 0.01' <<<"$err" || fail "the refusal does not name agent.tau: '$err'"
err=$("$metapg" evolve "$tmp/bf16.toml" --out "$tmp/other" --set learner.batch 2>&1)
[ $? -eq 2 ] && grep -q "expected KEY=VALUE" <<<"$err" || fail "a --set without '=': '$err'"
err=$("$metapg" evolve 2>&1)
grep -q -- 'or --resume --out DIR' <<<"$err" || fail "evolve without a config: '$err'"

# a training that never leaves the warm-up: 1 episode of 50 steps against 64 samples
err=$("$metapg" evolve "$tiny" --out "$tmp/never" --set train.episodes=1 2>&1)
rc=$?
[ $rc -eq 2 ] || fail "evolve that never learns: exit $rc, expected 2 ($err)"
grep -q 'train.episodes = 1 episode of 50 steps (env.episode_length) collect 50 transitions, fewer than the 64 train.min_replay waits for' \
  <<<"$err" || fail "evolve that never learns: message '$err'"
[ "$(wc -l <<<"$err")" -eq 1 ] || fail "the refusal is not one line: '$err'"
[ -e "$tmp/never" ] && fail "the refused evolve left $tmp/never behind"
printf '[experiment]\nenv = "pendulum"\npreset = "quick"\n[training]\n"train.episodes" = 2\n' \
  >"$tmp/two.toml"
err=$("$metapg" evolve "$tmp/two.toml" --out "$tmp/never" 2>&1)
[ $? -eq 2 ] && grep -q 'train.episodes = 2 episodes of 200 steps .* fewer than the 1000 train.min_replay' \
  <<<"$err" || fail "the file that never learns: '$err'"
err=$("$metapg" tune --config "$tiny" --set train.episodes=1 --out "$tmp/tune-never" 2>&1)
rc=$?
[ $rc -eq 2 ] || fail "tune that never learns: exit $rc, expected 2 ($err)"
grep -q 'fewer than the 64 train.min_replay waits for.*(in all 324 configurations)' <<<"$err" ||
  fail "tune that never learns: message '$err'"
[ -e "$tmp/tune-never" ] && fail "the refused tune left $tmp/tune-never behind"
# train, a diagnostic run, only warns
err=$("$metapg" train --env pendulum_v1 --preset quick --seeds 0 --threads 1 \
  --set env.episode_length=50 --set train.episodes=1 --set agent.hidden=8,8 \
  --set eval.sweeps=false --set eval.episodes=1 2>&1 >/dev/null) || fail "train that never learns failed: $err"
grep -q '^warning: train.episodes = 1 episode of 50 steps' <<<"$err" || fail "train: no warning: '$err'"
# a grid half of which learns: a warning, and the tune runs
printf '[grid]\n"train.min_replay" = [32, 64]\n' >"$tmp/space.toml"
"$metapg" tune --config "$tiny" --set train.episodes=1 --space "$tmp/space.toml" \
  --out "$tmp/tune" --workers 1 >"$tmp/tune.log" 2>"$tmp/tune.err" ||
  fail "the half-learning tune exited $?: $(tail -3 "$tmp/tune.err")"
grep -q '^warning: the full budget (train.episodes = 1): 1 of 2 configurations never leave the warm-up' \
  "$tmp/tune.err" || fail "no warning for the half that never learns: $(cat "$tmp/tune.err")"

if [ $failures -eq 0 ]; then echo "evolve_set_test: all checks passed"; fi
exit $((failures > 0))
