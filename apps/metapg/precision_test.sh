#!/usr/bin/env bash
# engine.precision from the command line: run as `precision_test.sh path/to/metapg`.
# A reduced precision trains where oneDNN has a native bf16 kernel (AMX, or AVX512_BF16 for
# bf16 alone) and gives other numbers than f32 for the same seed; where it has not (here forced
# with ONEDNN_MAX_CPU_ISA), it is refused at start with one line and exit 2, before any training.
set -u
metapg="$1"
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
tiny=(--graph sac --env pendulum_v1 --preset quick --seeds 0 --threads 1
      --set train.episodes=3 --set train.min_replay=200 --set agent.hidden=32,32
      --set eval.sweeps=false --set eval.episodes=1)

err=$(ONEDNN_MAX_CPU_ISA=AVX512_CORE "$metapg" train "${tiny[@]}" --set engine.precision=bf16 2>&1)
rc=$?
[ $rc -eq 2 ] || fail "bf16 without native bf16: exit $rc, expected 2 ($err)"
grep -q 'engine.precision = "bf16" needs a CPU that multiplies bf16 natively' <<<"$err" ||
  fail "bf16 without native bf16: message '$err'"
grep -q 'ONEDNN_MAX_CPU_ISA=AVX512_CORE' <<<"$err" || fail "the refusal does not name the pin: '$err'"
[ "$(wc -l <<<"$err")" -eq 1 ] || fail "the refusal is not one line: '$err'"
grep -q 'episode' <<<"$err" && fail "training started before the refusal"

# the paper preset trains in bf16: without native bf16 it is refused in the same way, saying how to
# choose f32, and runs once f32 is chosen.
paper=(--graph sac --env pendulum_v1 --preset paper --seeds 0 --threads 1
       --set train.episodes=2 --set train.min_replay=100 --set agent.hidden=16,16
       --set eval.sweeps=false --set eval.episodes=1)
err=$(ONEDNN_MAX_CPU_ISA=AVX512_CORE "$metapg" train "${paper[@]}" 2>&1)
rc=$?
[ $rc -eq 2 ] || fail "paper preset without native bf16: exit $rc, expected 2"
grep -q -- '--set engine.precision=f32' <<<"$err" || fail "the refusal does not say how: '$err'"
ONEDNN_MAX_CPU_ISA=AVX512_CORE "$metapg" train "${paper[@]}" --set engine.precision=f32 \
  >/dev/null 2>&1 || fail "paper preset with f32 failed without native bf16"

# evolve refuses before it creates the output directory, and a worker refuses too.
tmp=$(mktemp -d)
trap 'pkill -9 -f "$tmp" 2>/dev/null; rm -rf "$tmp"' EXIT  # no run of this test outlives it
printf '[experiment]\nenv = "pendulum"\npreset = "quick"\n[training]\n"engine.precision" = "bf16"\n' \
  >"$tmp/bf16.toml"
err=$(ONEDNN_MAX_CPU_ISA=AVX512_CORE "$metapg" evolve "$tmp/bf16.toml" --out "$tmp/run" 2>&1)
rc=$?
[ $rc -eq 2 ] || fail "evolve bf16 without native bf16: exit $rc, expected 2 ($err)"
grep -q 'needs a CPU that multiplies bf16 natively' <<<"$err" || fail "evolve: message '$err'"
[ -e "$tmp/run" ] && fail "evolve left $tmp/run behind"

# with local workers on a shared store it refuses in the same way; a coordinator only (a
# shared store, --workers 0) trains nothing, so it coordinates the bf16 experiment on a machine
# without native bf16, saying so, while a worker on that machine refuses to take its jobs.
err=$(ONEDNN_MAX_CPU_ISA=AVX512_CORE "$metapg" evolve "$tmp/bf16.toml" --out "$tmp/run" \
  --store "$tmp/shared.db" --workers 1 2>&1)
rc=$?
[ $rc -eq 2 ] || fail "evolve bf16, a local worker on a shared store, without native bf16: exit $rc ($err)"
[ -e "$tmp/shared.db" ] && fail "the refused evolve created $tmp/shared.db"
ONEDNN_MAX_CPU_ISA=AVX512_CORE "$metapg" evolve "$tmp/bf16.toml" --out "$tmp/coordinator" \
  --store "$tmp/shared.db" --workers 0 >"$tmp/coordinator.log" 2>&1 &
coordinator=$!
for _ in $(seq 1 300); do
  grep -q 'worker processes' "$tmp/coordinator.log" && break
  kill -0 $coordinator 2>/dev/null || break
  sleep 0.1
done
grep -q '^0 worker processes' "$tmp/coordinator.log" ||
  fail "coordinator only, bf16 without native bf16: did not start: $(cat "$tmp/coordinator.log")"
grep -q 'note: this machine could not train engine.precision = "bf16" (no native kernel' "$tmp/coordinator.log" ||
  fail "coordinator only: no note that this machine cannot train bf16: $(cat "$tmp/coordinator.log")"
# (a worker on a store with no experiment yet waits for one: the timeout keeps a failure here
# from hanging the test)
err=$(ONEDNN_MAX_CPU_ISA=AVX512_CORE timeout 60 "$metapg" worker --store "$tmp/shared.db" 2>&1)
rc=$?
[ $rc -eq 2 ] || fail "a worker without native bf16 on a bf16 experiment: exit $rc, expected 2 ($err)"
grep -q 'needs a CPU that multiplies bf16 natively' <<<"$err" || fail "worker: message '$err'"
kill -0 $coordinator 2>/dev/null || fail "the coordinator stopped: $(cat "$tmp/coordinator.log")"
kill -TERM $coordinator 2>/dev/null
# never a bare wait: a coordinator that ignored SIGTERM would hang the suite
for _ in $(seq 1 300); do kill -0 $coordinator 2>/dev/null || break; sleep 0.1; done
if kill -0 $coordinator 2>/dev/null; then
  fail "the coordinator did not stop on SIGTERM"
  kill -9 $coordinator
fi
wait $coordinator
running=$(python3 -c "import sqlite3,sys; print(sqlite3.connect(sys.argv[1]).execute(\"select count(*) from jobs where state='running'\").fetchone()[0])" "$tmp/shared.db" 2>&1)
[ "$running" = "0" ] || fail "jobs left running after the refused worker: $running"

err=$("$metapg" train "${tiny[@]}" --set engine.precision=fp16 2>&1)
rc=$?
[ $rc -eq 2 ] || fail "fp16: exit $rc, expected 2"
grep -q "setting 'engine.precision': got 'fp16', expected f32, bf16x3 or bf16" <<<"$err" ||
  fail "fp16: message '$err'"

# On a CPU that multiplies bf16 natively, capped to AVX512_BF16 (which also turns AMX off):
# bf16 trains, bf16x3 (slower than f32 there) is refused with a line naming the kernel.
if grep -q -w -e avx512_bf16 -e amx_bf16 /proc/cpuinfo; then
  ONEDNN_MAX_CPU_ISA=AVX512_CORE_BF16 "$metapg" train "${tiny[@]}" --set engine.precision=bf16 \
    >/dev/null 2>&1 || fail "bf16 on AVX512_BF16 was refused or failed"
  err=$(ONEDNN_MAX_CPU_ISA=AVX512_CORE_BF16 "$metapg" train "${tiny[@]}" \
    --set engine.precision=bf16x3 2>&1)
  rc=$?
  [ $rc -eq 2 ] || fail "bf16x3 on AVX512_BF16: exit $rc, expected 2 ($err)"
  grep -q "needs the CPU.s AMX matrix engine (amx_bf16, amx_tile), and oneDNN picks 'brg:avx512_core_bf16'" \
    <<<"$err" || fail "bf16x3 on AVX512_BF16: message '$err'"
  grep -q -- '--set engine.precision=bf16 ' <<<"$err" || fail "bf16x3's refusal does not offer bf16: '$err'"
  [ "$(wc -l <<<"$err")" -eq 1 ] || fail "the bf16x3 refusal is not one line: '$err'"
else
  echo "note: no avx512_bf16 or amx_bf16 in /proc/cpuinfo, the native-bf16 checks were not run"
fi

# Where bf16 runs natively: bf16 trains, records its precision and differs from f32.
if ONEDNN_VERBOSE=0 "$metapg" train "${tiny[@]}" --set engine.precision=bf16 >/dev/null 2>&1; then
  out_f32=$("$metapg" train "${tiny[@]}" --set engine.precision=f32 2>&1 | grep -E '^fitness|^  train ') ||
    fail "f32 printed no fitness line"
  out_bf16=$("$metapg" train "${tiny[@]}" --set engine.precision=bf16 2>&1 | grep -E '^fitness|^  train ') ||
    fail "bf16 printed no fitness line"
  [ "$out_f32" != "$out_bf16" ] || fail "bf16 gave f32's numbers: '$out_bf16'"
  out_again=$("$metapg" train "${tiny[@]}" --set engine.precision=bf16 2>&1 | grep -E '^fitness|^  train ')
  [ "$out_again" = "$out_bf16" ] || fail "bf16 twice differs: '$out_bf16' / '$out_again'"
else
  echo "note: bf16 is refused here, only the refusal was checked"
fi

if [ $failures -eq 0 ]; then echo "precision_test: all checks passed"; fi
exit $((failures > 0))
