#!/usr/bin/env bash
# campaign-parallel.sh — a campaign split into N shards run by GNU parallel, on this machine or
# on many over ssh, then merged (README "Slurm and GNU parallel").
#
#   scripts/slurm/campaign-parallel.sh OUT RUNS SHARDS SCENARIO...
#   PARALLEL_OPTS="--sshloginfile hosts.txt" scripts/slurm/campaign-parallel.sh ...   # many machines
#
# Each shard I runs `rover campaign ... --shard I/SHARDS --out OUT/shard-I`; --joblog and
# --resume-failed make a rerun of the same command redo only the shards that did not finish
# (and each shard resumes its own runs.jsonl). Slots: parallel's default, one per core
# (override with PARALLEL_OPTS="-j N"). ROVER names the binary (default: rover on PATH).
# Needs GNU parallel (Debian package `parallel`).
set -euo pipefail
if [ $# -lt 4 ]; then
  echo "usage: $0 OUT RUNS SHARDS SCENARIO..." >&2
  exit 2
fi
out=$1
runs=$2
shards=$3
shift 3
rover=${ROVER:-rover}
mkdir -p "$out"
# shellcheck disable=SC2086 # PARALLEL_OPTS is a list of options
# A shard exits 4 when a run violated a monitor: still merged, and that status is the script's.
status=0
seq 0 $((shards - 1)) | parallel ${PARALLEL_OPTS:-} --joblog "$out/joblog.tsv" --resume-failed \
  "$rover" campaign "$@" --runs "$runs" --shard "{}/$shards" --out "$out/shard-{}" --quiet || status=$?
shard_dirs=()
for i in $(seq 0 $((shards - 1))); do shard_dirs+=("$out/shard-$i"); done
"$rover" campaign merge "${shard_dirs[@]}" --out "$out/merged" || status=$?
exit "$status"
