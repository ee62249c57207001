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

if [ $failures -eq 0 ]; then echo "cli_test: all checks passed"; fi
exit $failures
