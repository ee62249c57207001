#!/usr/bin/env bash
# End-to-end checks of the metapg command line: run as `cli_test.sh path/to/metapg`.
set -u
metapg="$1"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

out=$("$metapg" graph show sac) || fail "graph show sac exited $?"
grep -qF 'L_π = E[log π(ã_t|s_t) − min(Q1(s_t, ã_t), Q2(s_t, ã_t))]' <<<"$out" || fail "show: Eq. 8 missing: $out"
grep -qF 'L_Q = E[(y1 − Q1(s_t, a_t))²] + E[(y1 − Q2(s_t, a_t))²]' <<<"$out" || fail "show: Eq. 9 missing: $out"

hash_sac=$("$metapg" graph check sac | grep '^hash ') || fail "check sac printed no hash line"
[[ "$hash_sac" =~ ^hash\ [0-9a-f]{16}$ ]] || fail "check: bad hash line '$hash_sac'"

"$metapg" graph save sac "$tmp/sac.json" >/dev/null || fail "save exited $?"
hash_file=$("$metapg" graph check "$tmp/sac.json" | grep '^hash ')
[ "$hash_file" = "$hash_sac" ] || fail "saved graph hashes to '$hash_file', not '$hash_sac'"
hash_other_pad=$("$metapg" graph check sac --seed 5 | grep '^hash ')
[ "$hash_other_pad" = "$hash_sac" ] || fail "padding changed the hash"

"$metapg" graph dot sac | grep -q '^digraph loss {' || fail "dot: no digraph"

echo '{"format": "metapg-graph", "version": 9, "nodes": []}' >"$tmp/bad.json"
err=$("$metapg" graph check "$tmp/bad.json" 2>&1); rc=$?
[ $rc -eq 2 ] || fail "bad graph file: exit $rc, expected 2"
grep -q "bad.json: field 'version'" <<<"$err" || fail "bad graph file: message '$err'"

err=$("$metapg" graph check "$tmp/missing.json" 2>&1); rc=$?
[ $rc -eq 2 ] || fail "missing file: exit $rc"
grep -q "cannot open" <<<"$err" || fail "missing file: message '$err'"

# a graph whose policy loss ignores the policy is reported invalid with exit 1.
python3 - "$tmp/sac.json" "$tmp/frozen.json" <<'PY' || fail "could not build the frozen graph"
import json, sys
g = json.load(open(sys.argv[1]))
g["nodes"][-2]["inputs"] = [g["nodes"][-1]["inputs"][0]]  # L_π := L_Q
json.dump(g, open(sys.argv[2], "w"))
PY
out=$("$metapg" graph check "$tmp/frozen.json" 2>&1); rc=$?
[ $rc -eq 1 ] || fail "frozen graph: exit $rc, expected 1 ($out)"
grep -q "^invalid: the policy loss" <<<"$out" || fail "frozen graph: message '$out'"

"$metapg" graph show >/dev/null 2>&1 && fail "graph show without a graph succeeded"
"$metapg" graph frobnicate >/dev/null 2>&1 && fail "unknown subcommand succeeded"

# env list: each task's action space and whether it terminates.
out=$("$metapg" env list) || fail "env list exited $?"
grep -A2 '^cartpole_v1$' <<<"$out" | grep -qF 'obs 4, actions discrete 2, 500 steps of 0.02 s, terminates, returns [0, 500]' ||
  fail "env list: cartpole_v1 line: $out"
grep -A2 '^acrobot_v1$' <<<"$out" | grep -qF 'obs 6, actions discrete 3, 500 steps of 0.2 s, terminates, returns [-500, 0]' ||
  fail "env list: acrobot_v1 line: $out"
grep -A2 '^mountaincar_v0$' <<<"$out" | grep -qF 'obs 2, actions discrete 3, 200 steps of 1 s, terminates, returns [-200, 0]' ||
  fail "env list: mountaincar_v0 line: $out"
grep -A2 '^pendulum$' <<<"$out" | grep -qF 'obs 3, actions continuous 1, 2000 steps of 0.05 s, never terminates' ||
  fail "env list: pendulum line: $out"

# env rollout: action 0 drops CartPole's pole, so every episode terminates early and its
# return (+1 a step) is its length.
out=$("$metapg" env rollout cartpole_v1 --episodes 3 --seed 1) || fail "rollout cartpole_v1 exited $?"
[ "$(grep -c '^episode' <<<"$out")" -eq 3 ] || fail "rollout cartpole_v1: not 3 episodes: $out"
while read -r ret steps; do
  [ "$ret" = "$steps.000" ] && [ "$steps" -lt 500 ] || fail "rollout cartpole_v1 zero: return $ret, $steps steps"
done < <(sed -n 's/^episode [0-9]*: return \([-0-9.]*\)  steps \([0-9]*\) (terminated)  faults none$/\1 \2/p' <<<"$out")
[ "$(grep -c '(terminated)  faults none$' <<<"$out")" -eq 3 ] || fail "rollout cartpole_v1 zero: $out"
# random actions are valid indices (no fault); MountainCar never reaches the flag by chance.
out=$("$metapg" env rollout mountaincar_v0 --policy random --episodes 2) || fail "rollout mountaincar_v0 exited $?"
[ "$(grep -c 'return -200.000  steps 200  faults none$' <<<"$out")" -eq 2 ] || fail "rollout mountaincar_v0 random: $out"
out=$("$metapg" env rollout acrobot_v1 --policy random --episodes 2 --episode-length 50) || fail "rollout acrobot_v1 exited $?"
[ "$(grep -c 'return -50.000  steps 50  faults none$' <<<"$out")" -eq 2 ] || fail "rollout acrobot_v1 random: $out"
# two seeds give different random CartPole episodes, one seed the same.
# (16 episodes: the short ones end, restart and end again while the long ones go on.)
a=$("$metapg" env rollout cartpole_v1 --policy random --episodes 16 --seed 3) || fail "rollout cartpole_v1 random exited $?"
b=$("$metapg" env rollout cartpole_v1 --policy random --episodes 16 --seed 3) || fail "rollout cartpole_v1 random exited $?"
c=$("$metapg" env rollout cartpole_v1 --policy random --episodes 16 --seed 4) || fail "rollout cartpole_v1 random exited $?"
[ "$(grep -c '(terminated)  faults none$' <<<"$a")" -eq 16 ] || fail "rollout cartpole_v1 random: $a"
a=$(grep '^episode' <<<"$a"); b=$(grep '^episode' <<<"$b"); c=$(grep '^episode' <<<"$c")
[ "$a" = "$b" ] || fail "rollout cartpole_v1 random: seed 3 gave two results"
[ "$a" != "$c" ] || fail "rollout cartpole_v1 random: seeds 3 and 4 gave the same episodes"

# a graph for continuous actions (sac, the default) is refused on a discrete task at start, by
# train and by an experiment config; a discrete warm start trains there.
refusal="the graph is typed for continuous actions; the task cartpole_v1 has discrete actions"
err=$("$metapg" train --graph sac --env cartpole_v1 --preset quick 2>&1); rc=$?
[ $rc -eq 2 ] || fail "train cartpole_v1: exit $rc, expected 2"
grep -qF "$refusal" <<<"$err" || fail "train cartpole_v1: message '$err'"
printf '[experiment]\nenv = "cartpole_v1"\npreset = "quick"\nwarm_start = "sac"\n' >"$tmp/discrete.toml"
err=$("$metapg" evolve "$tmp/discrete.toml" --out "$tmp/discrete_run" 2>&1); rc=$?
[ $rc -eq 2 ] || fail "evolve cartpole_v1: exit $rc, expected 2"
grep -qF "$refusal" <<<"$err" || fail "evolve cartpole_v1: message '$err'"
[ ! -e "$tmp/discrete_run" ] || fail "evolve cartpole_v1: wrote $tmp/discrete_run before refusing"
# without --graph a discrete task trains discrete SAC
out=$("$metapg" train --env cartpole_v1 --preset quick --seeds 0 --set train.episodes=3 --set eval.sweeps=false 2>&1) ||
  fail "train cartpole_v1 exited $?: $out"
grep -qF "training 'sac_discrete' on cartpole_v1" <<<"$out" || fail "train cartpole_v1 default graph: $out"
out=$("$metapg" train --graph dqn --env cartpole_v1 --preset quick --seeds 0 --set train.episodes=3 \
  --set train.acting=epsilon_greedy --set eval.sweeps=false 2>&1) || fail "train dqn cartpole_v1 exited $?: $out"
grep -qF "status ok" <<<"$out" || fail "train dqn cartpole_v1: $out"
"$metapg" graph show sac_discrete | grep -qF "L_π = E[sum_last(π(·|s_t)·(log π(·|s_t) − min(Q1(s_t, ·), Q2(s_t, ·))))]" ||
  fail "show sac_discrete: not the exact expectation"

# done_t (issue 23): sac_done shows d_t and hashes apart from sac; a graph file using done_t is
# refused on a task that never terminates, naming the file and the node.
"$metapg" graph show sac_done | grep -qF "sg(r_t + γ·(y1 − d_t·y1))" || fail "show sac_done: no d_t"
hash_done=$("$metapg" graph check sac_done | grep '^hash ')
[ -n "$hash_done" ] && [ "$hash_done" != "$hash_sac" ] || fail "sac_done: '$hash_done' vs sac's"
"$metapg" graph save sac_done "$tmp/sac_done.json" >/dev/null || fail "save sac_done exited $?"
err=$("$metapg" train --graph "$tmp/sac_done.json" --env pendulum --preset quick 2>&1); rc=$?
[ $rc -eq 2 ] || fail "train sac_done.json on pendulum: exit $rc, expected 2"
[ "$err" = "error: $tmp/sac_done.json: node 10 (done_t): the task pendulum does not offer this input; it offers the paper's ten inputs" ] ||
  fail "train sac_done.json on pendulum: message '$err'"
err=$("$metapg" tune --algorithm sac_done --env pendulum --preset quick --out "$tmp/tune_done" 2>&1); rc=$?
[ $rc -eq 2 ] || fail "tune sac_done on pendulum: exit $rc, expected 2"
grep -qF "sac_done: node 10 (done_t): the task pendulum does not offer this input" <<<"$err" ||
  fail "tune sac_done on pendulum: message '$err'"
[ ! -e "$tmp/tune_done" ] || fail "tune sac_done on pendulum: wrote $tmp/tune_done before refusing"

if [ $failures -eq 0 ]; then echo "cli_test: all checks passed"; fi
exit $failures
