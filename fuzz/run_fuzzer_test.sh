#!/usr/bin/env bash
# run_fuzzer.sh's verdicts on stand-in harnesses (shell scripts that print what libFuzzer
# prints): a run with executions passes; one with 0 executions, or whose log gives no count,
# fails and says why; a crash fails. Run as `run_fuzzer_test.sh` from anywhere.
set -u
here="$(cd "$(dirname "$0")" && pwd)"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
mkdir -p "$tmp/seeds"
# harness NAME EXIT_CODE LOG_LINES...: a fake fuzzer printing the lines on stderr
harness() {
  local name="$1" code="$2"
  shift 2
  {
    echo '#!/usr/bin/env bash'
    for line in "$@"; do printf 'echo %q >&2\n' "$line"; done
    echo "exit $code"
  } >"$tmp/$name"
  chmod +x "$tmp/$name"
}
# verdict NAME EXPECTED_RC PATTERN: runs it and checks the exit code and the message
verdict() {
  local out rc
  out=$("$here/run_fuzzer.sh" "$tmp/$1" "$tmp/seeds" "$tmp/work-$1" 1 2>&1)
  rc=$?
  [ $rc -eq "$2" ] || fail "$1: exit $rc, expected $2: $out"
  grep -q -- "$3" <<<"$out" || fail "$1: no '$3' in: $out"
}
harness ran 0 '#2 INITED cov: 10 ft: 10 corp: 1/1b exec/s: 0 rss: 30Mb' \
  'stat::number_of_executed_units: 1234' 'stat::peak_rss_mb: 30'
verdict ran 0 'ran: 1234 executions in 1 s, no findings'
# -fork=N: only the parent's status lines carry the count
harness forked 0 '#500: cov: 10 ft: 10 corp: 1 exec/s: 50 oom/timeout/crash: 0/0/0 time: 1s' \
  '#900: cov: 10 ft: 10 corp: 1 exec/s: 50 oom/timeout/crash: 0/0/0 time: 2s'
verdict forked 0 'forked: 900 executions'
harness zero 0 'stat::number_of_executed_units: 0'
verdict zero 1 'FAIL: zero exited 0 after 0 executions in 1 s: it fuzzed nothing'
harness silent 0 'INFO: Seed: 1'
verdict silent 1 'FAIL: silent exited 0 but its log gives no execution count'
harness crashed 77 '==1==ERROR: AddressSanitizer: heap-buffer-overflow' \
  'stat::number_of_executed_units: 12'
verdict crashed 1 'FAIL: crashed exited 77 after 12 executions'
if [ $failures -eq 0 ]; then echo "run_fuzzer_test: all checks passed"; fi
exit $((failures > 0))
