#!/usr/bin/env bash
# metapg blend: run as `blend_test.sh path/to/metapg`. The ends of the curve are the two
# algorithms themselves, trained as `metapg train` trains them (the same fitness to the digit),
# a blend of an algorithm with itself is that algorithm, and bad weights are one-line errors.
set -u
metapg="$1"
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
tiny=(--env pendulum_v1 --seeds 0,1 --threads 1 --set train.episodes=3 --set train.min_replay=200
      --set agent.hidden=16,16 --set eval.sweeps=false --set eval.episodes=1)

"$metapg" graph save sac "$tmp/sac.json" >/dev/null || fail "graph save sac"
"$metapg" blend sac "$tmp/sac.json" --weights 0,0.5,1 --out "$tmp/b" "${tiny[@]}" >"$tmp/log" 2>&1 ||
  fail "blend failed: $(cat "$tmp/log")"
[ "$(wc -l <"$tmp/b/curve.csv")" -eq 4 ] || fail "curve.csv: $(cat "$tmp/b/curve.csv")"
for w in 0 0.5 1; do
  [ -f "$tmp/b/blend-$w.json" ] || fail "no blend-$w.json"
  hash=$("$metapg" graph check "$tmp/b/blend-$w.json" | sed -n 's/^hash //p')
  # 0.5·L + 0.5·L is L exactly in float: every weight of SAC with itself is SAC
  [ "$hash" = "1026355a98c4388d" ] || fail "blend-$w of SAC with itself has hash '$hash'"
done
# the curve's fitness at every weight is `metapg train`'s for SAC on the same seeds
want=$("$metapg" train --graph sac --preset quick "${tiny[@]}" 2>&1 | sed -n 's/^fitness .*: perf \([0-9.]*\)  gen \([0-9.]*\)$/\1,\2/p')
[ -n "$want" ] || fail "train printed no fitness"
while IFS=, read -r w hash perf gen rest; do
  [ "$w" = weight ] && continue
  got=$(printf '%.4f,%.4f' "$perf" "$gen")
  [ "$got" = "$want" ] || fail "w = $w: fitness $got, train gives $want"
done <"$tmp/b/curve.csv"

# on a run: the ends of the curve are meta-validation's own scores, to the digit (the run's
# training settings and validation seeds, derived as meta-validation derives them)
"$metapg" evolve "$(dirname "$0")/testdata/tiny_evolution.toml" --out "$tmp/run" >"$tmp/run.log" 2>&1 ||
  fail "tiny evolution failed: $(tail -3 "$tmp/run.log")"
"$metapg" blend "$tmp/run@perf" sac --weights 0,0.5,1 --out "$tmp/rb" >"$tmp/rb.log" 2>&1 ||
  fail "blend on a run failed: $(tail -3 "$tmp/rb.log")"
validation() {  # hash: valid_perf,valid_gen from pareto.csv, 4 decimals
  awk -F, -v h="$1" '$2 == h { printf "%.4f,%.4f", $5, $6 }' "$tmp/run/pareto.csv"
}
end_fitness() {  # weight: perf,gen from curve.csv, 4 decimals
  awk -F, -v w="$1" '$1 == w { printf "%.4f,%.4f", $3, $4 }' "$tmp/rb/curve.csv"
}
best=$(awk -F, 'NR > 1 && $4 == 1 { print $2 }' "$tmp/run/pareto.csv" | head -1)
[ -n "$(validation 1026355a98c4388d)" ] || fail "the warm start is not in pareto.csv"
[ "$(end_fitness 0)" = "$(validation 1026355a98c4388d)" ] ||
  fail "w = 0 (SAC) scores $(end_fitness 0), meta-validation $(validation 1026355a98c4388d)"
[ "$(end_fitness 1)" = "$(validation "$best")" ] ||
  fail "w = 1 ($best) scores $(end_fitness 1), meta-validation $(validation "$best")"
grep -q "^1,$best,.*,on$" "$tmp/rb/curve.csv" || fail "w = 1 is not placed on the front: $(cat "$tmp/rb/curve.csv")"

# the run's report draws the curve over its Pareto set, each point placed against the front
[ -f "$tmp/rb/blend.json" ] || fail "no blend.json"
grep -q '"run": "'"$tmp/run"'"' "$tmp/rb/blend.json" || fail "blend.json names no run: $(cat "$tmp/rb/blend.json")"
grep -q "metapg report $tmp/run --blend $tmp/rb" "$tmp/rb.log" || fail "blend does not say how to draw it"
"$metapg" report "$tmp/run" --blend "$tmp/rb" --out "$tmp/with-blend.html" >"$tmp/report.log" 2>&1 ||
  fail "report --blend failed: $(cat "$tmp/report.log")"
grep -q 'id="chart-blends"' "$tmp/with-blend.html" || fail "the report has no blend chart"
grep -q "scored exactly as this run's meta-validation" "$tmp/with-blend.html" ||
  fail "the report does not say how the blend was scored"
[ "$(grep -c '<tr><td>[01.5]*</td><td><code>' "$tmp/with-blend.html")" -eq 3 ] ||
  fail "the report's blend table does not hold the 3 weights"
cp "$tmp/with-blend.html" "$tmp/before.html"
err=$("$metapg" report "$tmp/run" --blend "$tmp/nowhere" --out "$tmp/with-blend.html" 2>&1)
[ $? -eq 2 ] || fail "a missing blend directory: not exit 2 ($err)"
grep -q "nowhere/curve.csv: missing" <<<"$err" || fail "a missing blend directory is not named: '$err'"
cmp -s "$tmp/before.html" "$tmp/with-blend.html" || fail "a refused report changed the one written"

for bad in 0.3 1.5 x; do
  err=$("$metapg" blend sac sac --weights "$bad" --out "$tmp/bad" "${tiny[@]}" 2>&1)
  rc=$?
  [ $rc -eq 2 ] || fail "weight $bad: exit $rc, expected 2"
  grep -q "blend weight '$bad': expected a number in \[0, 1\] that is a multiple of 1/16" <<<"$err" ||
    fail "weight $bad: message '$err'"
  [ "$(wc -l <<<"$err")" -eq 1 ] || fail "weight $bad: not one line: '$err'"
done
[ -e "$tmp/bad" ] && fail "a refused blend left its directory"
err=$("$metapg" blend sac "$tmp/missing.json" --out "$tmp/m" "${tiny[@]}" 2>&1)
[ $? -eq 2 ] || fail "a missing graph file: not exit 2 ($err)"
grep -q "missing.json" <<<"$err" || fail "a missing graph file is not named: '$err'"

if [ $failures -eq 0 ]; then echo "blend_test: all checks passed"; fi
exit $((failures > 0))
