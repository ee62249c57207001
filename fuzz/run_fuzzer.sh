#!/usr/bin/env bash
# Runs one libFuzzer harness for a bounded time and fails on any crash, leak, timeout or
# sanitizer report, printing the input that found it, and on a run whose log shows no input
# executed (a count of zero, or none at all). Seeds come from the repository's corpus; what the
# run finds goes to a working corpus (in the build directory), which the next run of the same
# build starts from. Used by ctest (cmake/fuzz_tests.cmake) and by hand:
#   fuzz/run_fuzzer.sh FUZZER SEED_DIR WORK_DIR [SECONDS] [extra libFuzzer flags...]
set -u
fuzzer="$1" seeds="$2" work="$3" seconds="${4:-30}"
shift $(( $# < 4 ? $# : 4 ))
[ -x "$fuzzer" ] || { echo "run_fuzzer: no harness at $fuzzer (is clang installed?)"; exit 1; }
mkdir -p "$work"
artifacts=$(mktemp -d)
log="$artifacts/fuzz.log"
trap 'rm -rf "$artifacts"' EXIT
dict=()
[ -f "$seeds.dict" ] && dict=(-dict="$seeds.dict")
# halt on the first UBSan report; leaks are on by default (detect_leaks) with ASan on Linux
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"
export ASAN_OPTIONS="detect_leaks=1:allocator_may_return_null=1${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
"$fuzzer" -max_total_time="$seconds" -timeout=25 -rss_limit_mb=2560 -print_final_stats=1 \
  -artifact_prefix="$artifacts/" "${dict[@]}" "$@" "$work" "$seeds" >"$log" 2>&1
rc=$?
runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
# with -fork=N the parent prints no final stats, only its status lines "#RUNS: cov: ..."
[ -n "$runs" ] || runs=$(sed -n 's/^#\([0-9][0-9]*\): .*/\1/p' "$log" | tail -1)
corpus=$(ls "$work" | wc -l)
name=$(basename "$fuzzer")
if [ $rc -ne 0 ]; then
  echo "FAIL: $name exited $rc after ${runs:-?} executions; its log ends:"
  tail -n 80 "$log"
  for f in "$artifacts"/crash-* "$artifacts"/leak-* "$artifacts"/timeout-* "$artifacts"/oom-* \
           "$artifacts"/slow-unit-*; do
    [ -f "$f" ] || continue
    echo "--- the input that found it ($(basename "$f"), $(stat -c %s "$f") bytes), as hex:"
    od -A d -t x1z -v "$f" | head -n 200
    echo "--- as base64 (decode with base64 -d > input; rerun with: $fuzzer input):"
    base64 -w 0 "$f" | head -c 20000; echo
  done
  exit 1
fi
# a harness that never ran an input (it exits at once, or a changed libFuzzer prints its counts
# otherwise) found nothing because it looked at nothing: that is no pass
case "$runs" in
  '' | *[!0-9]*)
    echo "FAIL: $name exited 0 but its log gives no execution count (no" \
         "'stat::number_of_executed_units:' and no '#N:' status line), so it cannot be told" \
         "to have fuzzed anything; its log ends:"
    tail -n 40 "$log"
    exit 1 ;;
  *)
    if [ "$runs" -eq 0 ]; then
      echo "FAIL: $name exited 0 after 0 executions in $seconds s: it fuzzed nothing; its log ends:"
      tail -n 40 "$log"
      exit 1
    fi ;;
esac
echo "$name: $runs executions in $seconds s, no findings (working corpus $corpus inputs)"
