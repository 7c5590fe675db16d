#!/usr/bin/env python3
"""Prints what two runs of one batch must agree on: the summary without its provenance and
timings, then each trial's outcome. Usage: batch_outcome.py RESULT_DIR"""
import json
import sys

d = sys.argv[1]
with open(d + "/summary.json") as f:
    s = json.load(f)
for k in ("provenance", "speed", "components"):
    s.pop(k, None)
print(json.dumps(s, sort_keys=True))
# In trial order: a run with --jobs writes each record as its trial ends, merge in trial order.
with open(d + "/trials.jsonl") as f:
    records = sorted((json.loads(line) for line in f), key=lambda r: r["trial"])
for r in records:
    print(r["trial"], r["seed"], r["instance"], r["attempt"], r["success"], r["failed_stage"], r["reason"])
