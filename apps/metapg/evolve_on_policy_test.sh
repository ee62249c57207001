#!/usr/bin/env bash
# End-to-end checks of an on-policy `metapg evolve` (issue 24) on a tiny config from the ppo
# warm start: the run finishes with a non-empty front, its tables and report; two runs (2 and
# 1 workers) give the same Pareto set; a resume with the other trainer family is refused in
# one line naming train.family; a tune and a transfer of its front tune PPO beside it. Run as `evolve_on_policy_test.sh path/to/metapg`.
set -u
metapg="$1"
here="$(cd "$(dirname "$0")" && pwd)"
config="$here/testdata/tiny_on_policy_evolution.toml"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

"$metapg" evolve "$config" --out "$tmp/two" --workers 2 >"$tmp/two.log" 2>&1 ||
  fail "2-worker run exited $?: $(tail -5 "$tmp/two.log")"
[ -f "$tmp/two/pareto.csv" ] && [ -f "$tmp/two/report.html" ] || fail "no pareto.csv or report.html"
grep -q "<- warm start" "$tmp/two.log" || fail "no Pareto table printed"
# the front: rows of pareto.csv whose pareto column is 1
front=$(awk -F, 'NR > 1 && $4 == 1' "$tmp/two/pareto.csv" | wc -l)
[ "$front" -ge 1 ] || fail "empty front: $(cat "$tmp/two/pareto.csv")"
grep -q '^"train.family" = "on_policy"$' "$tmp/two/config.toml" || fail "the stored config has no family"
"$metapg" show "$tmp/two" --tables | grep -q "warm-start PPO" || fail "show --tables names no PPO row"

"$metapg" evolve "$config" --out "$tmp/one" --workers 1 >"$tmp/one.log" 2>&1 ||
  fail "1-worker run exited $?: $(tail -5 "$tmp/one.log")"
cmp -s "$tmp/one/pareto.csv" "$tmp/two/pareto.csv" || fail "two runs gave different Pareto sets"

err=$("$metapg" evolve --resume --out "$tmp/two" --set train.family=off_policy 2>&1) &&
  fail "a resume with train.family=off_policy was not refused"
grep -q "^error: refusing to resume $tmp/two: " <<<"$err" || fail "the refusal does not say so: $err"
[ "$(wc -l <<<"$err")" -eq 1 ] || fail "the refusal is not one line: $err"
grep -q "train.family" <<<"$err" || fail "the refusal does not name train.family: $err"

# transfer of the run's front onto its own task: the tuned baseline is PPO (SAC cannot train on
# the on-policy family), and every cell has a score
printf '[grid]\n"rollout.learning_rate" = [2.5e-4, 1e-3]\n' >"$tmp/space.toml"
"$metapg" transfer "$tmp/two" --config "$config" --space "$tmp/space.toml" --out "$tmp/transfer" \
  --workers 2 >"$tmp/transfer.log" 2>&1 || fail "transfer exited $?: $(tail -3 "$tmp/transfer.log")"
grep -q "^| PPO (tuned) | [0-9]" "$tmp/transfer/transfer.md" ||
  fail "no scored PPO row: $(cat "$tmp/transfer/transfer.md" 2>/dev/null)"
grep -q "failed" "$tmp/transfer/transfer.md" && fail "a transfer cell failed: $(cat "$tmp/transfer/transfer.md")"

# a tune without --algorithm tunes PPO there (sac cannot train on discrete actions), and the
# run's tables name its rows
"$metapg" tune --config "$config" --space "$tmp/space.toml" --out "$tmp/tune" --workers 2 \
  >"$tmp/tune.log" 2>&1 || fail "tune exited $?: $(tail -3 "$tmp/tune.log")"
"$metapg" show "$tmp/two" --tables --tune "$tmp/tune" | grep -q "^| PPO HPT Perf | [0-9]" ||
  fail "show --tables --tune has no PPO HPT row: $("$metapg" show "$tmp/two" --tables --tune "$tmp/tune" 2>&1)"

if [ $failures -eq 0 ]; then echo "evolve_on_policy_test: all checks passed"; fi
exit $failures
