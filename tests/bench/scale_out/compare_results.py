#!/usr/bin/env python3
"""Whether two plan batches (summary.json and every plan.json it points at) are the same, timings
and thread counts apart: `compare_results.py A/summary.json MERGED/summary.json`. Exit 1 if not."""
import json
import os
import sys


def strip(j):
    if isinstance(j, dict):
        return {k: strip(v) for k, v in j.items() if k not in ('timings', 'threads')}
    if isinstance(j, list):
        return [strip(v) for v in j]
    return j


def rows(summary):
    out = []
    for row in json.load(open(summary))['results']:
        row = dict(row)
        row['plan_json'] = strip(json.load(open(os.path.join(os.path.dirname(summary), row.pop('plan')))))
        out.append(row)
    return out


a, b = rows(sys.argv[1]), rows(sys.argv[2])
different = [i for i, (x, y) in enumerate(zip(a, b)) if x != y]
print(f'{len(a)} and {len(b)} rows;', 'identical' if a == b else f'different rows: {different[:10]}')
sys.exit(0 if a == b else 1)
