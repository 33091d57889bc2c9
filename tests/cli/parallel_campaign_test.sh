#!/usr/bin/env bash
# parallel_campaign_test.sh ROVER SCENARIO REPO — the GNU parallel recipe (label campaign): runs
# scripts/slurm/campaign-parallel.sh with 3 shards on this machine, and checks that the merged
# summary.json equals the one-process run's apart from `timing`, that the shards split the runs,
# and that a rerun of the same command (--resume-failed) redoes nothing. Exit 77 (ctest: skipped)
# with one line where GNU parallel is not installed.
set -euo pipefail
rover=$1
scenario=$2
repo=$3
runs=9
command -v parallel >/dev/null || { echo "parallel_campaign_test: skipped: GNU parallel not installed (Debian package parallel)"; exit 77; }
work=$(mktemp -d "${TMPDIR:-/tmp}/mer_parallel_test.XXXXXX")
trap 'rm -rf "$work"' EXIT

"$rover" campaign "$scenario" --runs "$runs" --quiet --out "$work/single" >/dev/null
ROVER="$rover" PARALLEL_OPTS="-j 2" "$repo/scripts/slurm/campaign-parallel.sh" "$work/par" "$runs" 3 "$scenario" >/dev/null
before=$(cat "$work"/par/shard-*/runs.jsonl | md5sum)
ROVER="$rover" PARALLEL_OPTS="-j 2" "$repo/scripts/slurm/campaign-parallel.sh" "$work/par" "$runs" 3 "$scenario" >/dev/null
after=$(cat "$work"/par/shard-*/runs.jsonl | md5sum)
[ "$before" = "$after" ] || { echo "a rerun of the recipe changed the shards' runs.jsonl"; exit 1; }

python3 "$repo/tests/cli/compare_campaign_summaries.py" "$work/single" "$work/par/merged" "$runs" \
  "$work"/par/shard-{0,1,2}
echo "parallel: 3 shards, $runs runs, merged summary equals the single-process one; a rerun redid nothing"
