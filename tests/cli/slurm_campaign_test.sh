#!/usr/bin/env bash
# slurm_campaign_test.sh ROVER SCENARIO REPO — the campaign on a real Slurm (label campaign):
# starts a single-node cluster on localhost (scripts/slurm/local-cluster.sh: munged, slurmctld,
# slurmd, a generated slurm.conf), submits a 4-task array of scripts/slurm/campaign.sbatch,
# waits, merges the shards and checks that the merged summary.json equals the one-process run's
# apart from `timing`, and that the shards split the runs. Exit 77 (ctest: skipped) with one line
# only where the daemons cannot start.
#
# The daemons daemonize: they are no descendants of this script, so a ctest timeout (SIGKILL to
# the script and its descendants; no trap runs) would leave them running. A watchdog outside this
# process tree (setsid -f: its own session, reparented away from us) stops the cluster — its jobs,
# its daemons, whatever else carries its slurm.conf — as soon as this script's pid is gone, however
# it ended; the normal exit's trap does the same at once. tests/cli/slurm_kill_test.sh kills this
# script as ctest would and checks nothing survives. MER_SLURM_TEST_MARK=FILE: write the cluster's
# directory there once the daemons are up, and skip the one-process reference run (for that test).
set -euo pipefail
rover=$1
scenario=$2
repo=$3
runs=8
work=$(mktemp -d "${TMPDIR:-/tmp}/mer_slurm_test.XXXXXX")
cluster="$work/cluster"
cleanup() {
  "$repo/scripts/slurm/local-cluster.sh" stop "$cluster" || true
  rm -rf "$work"
}
trap cleanup EXIT
mkdir -p "$cluster"
setsid -f bash -c 'while kill -0 "$1" 2>/dev/null; do sleep 0.5; done
  "$2/scripts/slurm/local-cluster.sh" stop "$3" >/dev/null 2>&1 || true
  rm -rf "$4"' slurm-test-watchdog "$$" "$repo" "$cluster" "$work" </dev/null >/dev/null 2>&1

# Ports of our own (two test runs on one machine must not meet on 16817).
export SLURM_PORT_BASE=$((20000 + ($$ % 10000) * 2))
status=0
"$repo/scripts/slurm/local-cluster.sh" start "$cluster" >/dev/null || status=$?
if [ "$status" -ne 0 ]; then
  exit "$status"  # 77: skipped, with local-cluster's one line
fi
export SLURM_CONF="$cluster/slurm.conf"
if [ -n "${MER_SLURM_TEST_MARK:-}" ]; then echo "$cluster" > "$MER_SLURM_TEST_MARK"; fi

# (Under MER_SLURM_TEST_MARK the test is to be killed mid-array: no reference run needed.)
[ -n "${MER_SLURM_TEST_MARK:-}" ] || "$rover" campaign "$scenario" --runs "$runs" --quiet --out "$work/single" >/dev/null
(cd "$work" && ROVER="$rover" timeout 240 sbatch --wait --array=0-3 --export=ALL \
  "$repo/scripts/slurm/campaign.sbatch" "$work/array" "$runs" "$scenario" >/dev/null)
"$rover" campaign merge "$work"/array/shard-* --out "$work/merged" >/dev/null

python3 "$repo/tests/cli/compare_campaign_summaries.py" "$work/single" "$work/merged" "$runs" \
  "$work"/array/shard-{0,1,2,3}
echo "slurm: 4 array tasks, $runs runs, merged summary equals the single-process one"
