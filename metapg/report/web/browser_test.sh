#!/usr/bin/env bash
# The report in a real browser: a tiny evolution (and the same with f_sample as a third
# objective, whose report adds the pairwise projections), `metapg report`, then headless Chromium
# (Debian's chromium, driven by puppeteer-core from node_modules here) opens the file from disk
# (browser_test.mjs says what fails it). Screenshots go to $METAPG_SCREENSHOT_DIR, by default
# ./report_screenshots in the directory ctest runs it in.
#   browser_test.sh path/to/metapg
set -u
metapg="$1"
here="$(cd "$(dirname "$0")" && pwd)"
config="$here/../../../apps/metapg/testdata/tiny_evolution.toml"
shots="${METAPG_SCREENSHOT_DIR:-$PWD/report_screenshots}"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for need in node "${CHROMIUM:-/usr/bin/chromium}"; do
  command -v "$need" >/dev/null || { echo "FAIL: $need is missing (scripts/install-deps installs it)"; exit 1; }
done
[ -d "$here/node_modules/puppeteer-core" ] \
  || { echo "FAIL: $here/node_modules lacks puppeteer-core (scripts/install-deps runs npm ci)"; exit 1; }
"$metapg" evolve "$config" --out "$tmp/run" --workers 1 >"$tmp/evolve.log" 2>&1 \
  || { echo "FAIL: the tiny run exited $?: $(tail -5 "$tmp/evolve.log")"; exit 1; }
grep -q "^report: $tmp/run/report.html" "$tmp/evolve.log" \
  || { echo "FAIL: evolve did not say where the report is: $(tail -3 "$tmp/evolve.log")"; exit 1; }
# a blend curve over the Pareto set: its chart must draw in the browser like every other
"$metapg" blend "$tmp/run@perf" sac --weights 0,0.5,1 --out "$tmp/blend" >"$tmp/blend.log" 2>&1 \
  || { echo "FAIL: metapg blend exited $?: $(tail -3 "$tmp/blend.log")"; exit 1; }
"$metapg" report "$tmp/run" --blend "$tmp/blend" --out "$tmp/report.html" >"$tmp/report.log" 2>&1 \
  || { echo "FAIL: metapg report exited $?: $(cat "$tmp/report.log")"; exit 1; }
grep -q 'id="chart-blends"' "$tmp/report.html" || { echo "FAIL: the report has no blend chart"; exit 1; }
grep -q "scored exactly as this run's meta-validation" "$tmp/report.html" \
  || { echo "FAIL: the blend of this run is not said to be scored as its meta-validation"; exit 1; }
# the same run as a reader sees it before meta-validation: no Pareto chart, the latest
# training front in the cards
cp "$tmp/run/experiment.db" "$tmp/running.db"
mkdir -p "$tmp/running" && mv "$tmp/running.db" "$tmp/running/experiment.db"
python3 -c "import sqlite3,sys; db=sqlite3.connect(sys.argv[1]); db.execute(\"update meta set value='[]' where key='validation_set'\"); db.commit()" "$tmp/running/experiment.db" \
  || { echo "FAIL: could not make the unvalidated copy"; exit 1; }
"$metapg" report "$tmp/running" >"$tmp/report.log" 2>&1 \
  || { echo "FAIL: metapg report of the unvalidated copy exited $?: $(cat "$tmp/report.log")"; exit 1; }
# three objectives: the same tiny run ranked on (f_perf, f_gen, f_sample)
sed 's/^validation_seeds = .*/&\nobjectives = ["perf", "gen", "sample"]/' "$config" >"$tmp/three.toml"
grep -q '^objectives = \["perf", "gen", "sample"\]$' "$tmp/three.toml" \
  || { echo "FAIL: could not write the three-objective config"; exit 1; }
"$metapg" evolve "$tmp/three.toml" --out "$tmp/three" --workers 1 >"$tmp/three.log" 2>&1 \
  || { echo "FAIL: the three-objective run exited $?: $(tail -5 "$tmp/three.log")"; exit 1; }
cd "$here" || exit 1
status=0
node browser_test.mjs "$tmp/report.html" "$shots" || status=1
node browser_test.mjs "$tmp/running/report.html" "$shots/running" running || status=1
node browser_test.mjs "$tmp/three/report.html" "$shots/three" three || status=1
exit $status
