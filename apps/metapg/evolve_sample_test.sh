#!/usr/bin/env bash
# f_sample as a third objective end to end: run as `evolve_sample_test.sh path/to/metapg`.
# - A tiny run with objectives = ["perf", "gen", "sample"] finishes; pareto.csv, pareto.json,
#   `metapg show` and `metapg show --tables` carry f_sample; a two-objective run's do not.
# - A resume with other objectives is refused in one line naming both lists, either way.
set -u
metapg="$1"
here="$(cd "$(dirname "$0")" && pwd)"
tiny="$here/testdata/tiny_evolution.toml"
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
sed 's/^validation_seeds = .*/&\nobjectives = ["perf", "gen", "sample"]/' "$tiny" >"$tmp/three.toml"
grep -q '^objectives = \["perf", "gen", "sample"\]$' "$tmp/three.toml" || fail "could not write the config"

"$metapg" evolve "$tmp/three.toml" --out "$tmp/three" --workers 1 >"$tmp/three.log" 2>&1 ||
  fail "three-objective evolve exited $?: $(tail -5 "$tmp/three.log")"
head -1 "$tmp/three/pareto.csv" | grep -q ',valid_status,valid_sample,valid_sample_mean,valid_sample_std,train_sample,train_sample_mean,train_sample_std$' ||
  fail "pareto.csv lacks the f_sample columns: $(head -1 "$tmp/three/pareto.csv")"
python3 - "$tmp/three/pareto.json" <<'PY' || fail "pareto.json lacks f_sample"
import json, sys
rows = json.load(open(sys.argv[1]))
assert rows and all(0 <= r["validation"]["sample"] <= 1 for r in rows), rows
assert any(r["validation"]["sample"] > 0 for r in rows)
PY
grep -q 'valid sample (mean±std)' "$tmp/three.log" || fail "the final table has no f_sample column"
"$metapg" show "$tmp/three" --tables >"$tmp/tables.txt" 2>&1 || fail "show --tables exited $?"
grep -q '^| algorithm | f_perf | f_gen | f_sample |$' "$tmp/tables.txt" ||
  fail "show --tables has no f_sample column: $(head -4 "$tmp/tables.txt")"
grep -q '^| warm-start SAC | [0-9.]* ± [0-9.]* | [0-9.]* ± [0-9.]* | [0-9.]* ± [0-9.]* |$' "$tmp/tables.txt" ||
  fail "the warm start's row has no f_sample: $(grep warm "$tmp/tables.txt")"
"$metapg" show "$tmp/three" --tables --csv "$tmp/tables.csv" >/dev/null 2>&1 || fail "show --tables --csv exited $?"
head -1 "$tmp/tables.csv" | grep -q ',f_sample_mean,f_sample_sem,status$' || fail "tables CSV lacks f_sample"

# resume with the two objectives: refused in one line naming both
err=$("$metapg" evolve "$tiny" --resume --out "$tmp/three" --workers 1 2>&1)
rc=$?
[ $rc -eq 2 ] || fail "resume with two objectives: exit $rc, expected 2 ($err)"
[ "$(wc -l <<<"$err")" -eq 1 ] || fail "the refusal is not one line: '$err'"
grep -q "refusing to resume $tmp/three: it was run with objectives perf, gen, sample, the config gives perf, gen;" <<<"$err" ||
  fail "the refusal does not name both lists: '$err'"
# the same objectives resume (nothing left to do)
"$metapg" evolve "$tmp/three.toml" --resume --out "$tmp/three" --workers 1 >"$tmp/resume.log" 2>&1 ||
  fail "resume with the same objectives exited $?: $(tail -3 "$tmp/resume.log")"

# a two-objective run: no f_sample anywhere, and a resume with three is refused
"$metapg" evolve "$tiny" --out "$tmp/two" --workers 1 >"$tmp/two.log" 2>&1 ||
  fail "two-objective evolve exited $?: $(tail -5 "$tmp/two.log")"
head -1 "$tmp/two/pareto.csv" | grep -q 'sample' && fail "a two-objective pareto.csv has f_sample"
python3 -c 'import json,sys; assert not any("sample" in r["validation"] for r in json.load(open(sys.argv[1])))' \
  "$tmp/two/pareto.json" || fail "a two-objective pareto.json has f_sample"
"$metapg" show "$tmp/two" --tables >"$tmp/tables2.txt" 2>&1 || fail "show --tables exited $?"
grep -q '^| algorithm | f_perf | f_gen |$' "$tmp/tables2.txt" || fail "two-objective tables changed"
err=$("$metapg" evolve "$tmp/three.toml" --resume --out "$tmp/two" --workers 1 2>&1)
rc=$?
[ $rc -eq 2 ] || fail "resume with three objectives: exit $rc, expected 2 ($err)"
grep -q "it was run with objectives perf, gen, the config gives perf, gen, sample;" <<<"$err" ||
  fail "the refusal does not name both lists: '$err'"

# metapg train prints f_sample, the result JSON's, whatever the objectives
"$metapg" train --graph sac --env pendulum_v1 --preset quick --seeds 0,1 --threads 1 \
  --set train.episodes=3 --set train.min_replay=200 --set agent.hidden=16,16 \
  --set eval.sweeps=false --set eval.episodes=1 --json "$tmp/train.json" >"$tmp/train.log" 2>&1 ||
  fail "train exited $?: $(tail -3 "$tmp/train.log")"
printed=$(sed -n 's/^  sample efficiency: f_sample \([0-9.]*\) (raw .*$/\1/p' "$tmp/train.log")
stored=$(python3 -c 'import json,sys; print("%.4f" % json.load(open(sys.argv[1]))["fitness"]["sample"])' "$tmp/train.json")
[ -n "$printed" ] && [ "$printed" = "$stored" ] ||
  fail "train printed f_sample '$printed', its JSON holds '$stored'"

if [ $failures -gt 0 ]; then
  echo "$failures failure(s)"
  exit 1
fi
echo "evolve_sample_test passed"
