#!/usr/bin/env bash
# End-to-end checks of training settings in the genome ([genome], docs/CONFIG.md) on the tiny
# evolution: the same stores with 1 and 2 workers, the settings in `metapg show`, the graph
# files' equations, pareto.json and a store copy; a resume with another [genome] (or none)
# refused, naming it; a bad [genome] refused in one line naming the file and key. Run as
# `genome_test.sh path/to/metapg`.
set -u
metapg="$1"
here="$(cd "$(dirname "$0")" && pwd)"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
dump() { python3 "$here/testdata/dump_evaluations.py" "$1/experiment.db"; }

config="$tmp/genome.toml"
cat "$here/testdata/tiny_evolution.toml" - >"$config" <<'TOML'

[genome]
probability = 0.5
"agent.learning_rate" = [3e-4, 1e-3]
"learner.reward_scale" = [1, 5]
TOML

"$metapg" evolve "$config" --out "$tmp/two" --workers 2 >"$tmp/two.log" 2>&1 \
  || fail "2-worker run exited $?: $(tail -5 "$tmp/two.log")"
"$metapg" evolve "$config" --out "$tmp/one" --workers 1 >"$tmp/one.log" 2>&1 \
  || fail "1-worker run exited $?: $(tail -5 "$tmp/one.log")"
[ "$(dump "$tmp/one")" = "$(dump "$tmp/two")" ] || fail "1 and 2 workers gave different stores"
cmp -s "$tmp/one/pareto.csv" "$tmp/two/pareto.csv" || fail "1 and 2 workers gave different Pareto sets"
# keys are HASH-XXXXXXXX: the functional hash and the settings
keys=$(dump "$tmp/two")
grep -Eq '^[0-9a-f]{16}-[0-9a-f]{8} ' <<<"$keys" || fail "no genome key in the store: $(head -2 <<<"$keys")"

shown=$("$metapg" show "$tmp/two" --all)
grep -q "settings: agent.learning_rate=0.0003 learner.reward_scale=5" <<<"$shown" \
  || fail "show does not print the warm start's settings: $shown"
grep -q "<- warm start" <<<"$shown" || fail "show printed no table"
ls "$tmp/two/graphs/"*.txt >/dev/null 2>&1 || fail "no equations written"
for f in "$tmp/two/graphs/"*.txt; do
  grep -q "^training settings (evolved with the graph):" "$f" || fail "$f has no settings"
done
python3 - "$tmp/two/pareto.json" <<'PY' || fail "pareto.json lacks the settings"
import json, sys
rows = json.load(open(sys.argv[1]))
assert rows and all(set(r["settings"]) == {"agent.learning_rate", "learner.reward_scale"} for r in rows)
PY

mkdir "$tmp/copy"  # an experiment directory: the copy is its experiment.db
"$metapg" store copy "$tmp/two" "$tmp/copy" >/dev/null || fail "store copy exited $?"
[ "$("$metapg" show "$tmp/copy" --all | tail -n +2)" = "$(tail -n +2 <<<"$shown")" ] || fail "the copied store shows another table"

# a resume with another [genome], or none, is refused, naming it
sed 's/"learner.reward_scale" = \[1, 5\]/"learner.reward_scale" = [1, 5, 10]/' "$config" >"$tmp/other.toml"
err=$("$metapg" evolve "$tmp/other.toml" --out "$tmp/two" --resume 2>&1) && fail "resume with another [genome] was not refused"
grep -q 'genome.learner.reward_scale: \[1.0, 5.0\] -> \[1.0, 5.0, 10.0\]' <<<"$err" || fail "refusal does not name the genome key: $err"
err=$("$metapg" evolve "$here/testdata/tiny_evolution.toml" --out "$tmp/two" --resume 2>&1) && fail "resume without [genome] was not refused"
grep -q 'genome.agent.learning_rate: \[0.0003, 0.001\] -> (none)' <<<"$err" || fail "refusal does not name the dropped genome: $err"
"$metapg" evolve "$config" --out "$tmp/two" --resume >"$tmp/resume.log" 2>&1 || fail "resume with the same config exited $?"
cmp -s "$tmp/two/pareto.csv" "$tmp/one/pareto.csv" || fail "a resume of a finished run changed its results"

# bad input: one line naming the file and the key, exit 2, no output directory
bad() {  # expected text, then the [genome] lines
  local expected="$1"
  shift
  { cat "$here/testdata/tiny_evolution.toml"; printf '\n[genome]\n'; printf '%s\n' "$@"; } >"$tmp/bad.toml"
  err=$("$metapg" evolve "$tmp/bad.toml" --out "$tmp/bad" 2>&1); rc=$?
  [ $rc -eq 2 ] || fail "bad [genome] ($*): exit $rc, expected 2"
  [ "$(wc -l <<<"$err")" -eq 1 ] || fail "bad [genome] ($*): not one line: $err"
  grep -qF "bad.toml:" <<<"$err" && grep -qF "$expected" <<<"$err" || fail "bad [genome] ($*): $err"
  [ -e "$tmp/bad" ] && fail "a rejected [genome] left an output directory" && rm -rf "$tmp/bad"
}
bad "genome.learner.bach: not a training setting" '"learner.bach" = [16, 32]'
bad "genome.learner.batch:" '"learner.batch" = [16, "x"]'
bad "genome.agent.tau: expected a non-empty array" '"agent.tau" = []'
bad "genome.probability: expected a probability in [0, 1]" 'probability = 2' '"agent.tau" = [0.005, 0.01]'
bad "genome.agent.tau: the [training] value 0.005" '"agent.tau" = [0.01, 0.05]'

if [ $failures -eq 0 ]; then echo "genome_test: all checks passed"; fi
exit $failures
