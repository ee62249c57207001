# The evaluations of a SQLite experiment store without timings, one line per (key, phase) in
# key order: what the end-to-end tests compare between runs that must store the same results.
# Usage: python3 dump_evaluations.py STORE.db
import json
import sqlite3
import sys


def without_timings(x):
    if isinstance(x, dict):
        return {k: without_timings(v) for k, v in x.items() if "seconds" not in k}
    if isinstance(x, list):
        return [without_timings(v) for v in x]
    return x


db = sqlite3.connect(sys.argv[1])
cols = [r[1] for r in db.execute("pragma table_info(evaluations)")]
for row in db.execute("select * from evaluations order by functional_hash, phase"):
    r = dict(zip(cols, row))
    blob = json.loads(r.get("result_json") or "{}")
    print(r["functional_hash"], r["phase"], r["status"], r["perf"], r["gen"],
          json.dumps(without_timings(blob), sort_keys=True))
