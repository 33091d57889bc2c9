#!/usr/bin/env python3
"""compare_campaign_summaries.py SINGLE MERGED RUNS SHARD_DIR... — the check the Slurm and GNU
parallel campaign tests share: each shard's runs.jsonl holds RUNS / shards lines, and the merged
summary.json equals the single-process one apart from `timing`. Exit 1 naming what differs."""
import json
import pathlib
import sys


def summary(d):
    s = json.loads((pathlib.Path(d) / "summary.json").read_text())
    s.pop("timing")
    return s


single_dir, merged_dir, runs, shards = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4:]
counts = [len((pathlib.Path(d) / "runs.jsonl").read_text().splitlines()) for d in shards]
if counts != [runs // len(shards)] * len(shards):
    sys.exit(f"the shards did not split the runs: {counts}")
single, merged = summary(single_dir), summary(merged_dir)
if single["runs"] != runs:
    sys.exit(f"the single-process campaign ran {single['runs']} runs, not {runs}")
if single != merged:
    for key in single:
        if single[key] != merged.get(key):
            print(f"summary differs at {key}: single {single[key]} merged {merged.get(key)}")
    sys.exit(1)
