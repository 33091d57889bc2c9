#!/usr/bin/env bash
# slurm_kill_test.sh ROVER SCENARIO REPO — a killed Slurm test leaves no daemon behind (label
# campaign). Runs tests/cli/slurm_campaign_test.sh in a session of its own, waits until its array
# runs on the local cluster, then kills that session with SIGKILL — what ctest does on a timeout
# (the test and every descendant; no trap runs) — and checks that within 30 s nothing of the
# cluster is alive: not munged, slurmctld or slurmd (their pid files), nor any process carrying the
# cluster's slurm.conf (slurmstepd, the jobs: local-cluster.sh pids). Exit 77 (skipped, one line)
# where the cluster cannot start.
set -euo pipefail
rover=$1
scenario=$2
repo=$3
mark=$(mktemp "${TMPDIR:-/tmp}/mer_slurm_kill.XXXXXX")
rm -f "$mark"
log=$(mktemp "${TMPDIR:-/tmp}/mer_slurm_kill_log.XXXXXX")
trap 'rm -f "$mark" "$log"' EXIT

MER_SLURM_TEST_MARK=$mark setsid "$repo/tests/cli/slurm_campaign_test.sh" "$rover" "$scenario" "$repo" \
  >"$log" 2>&1 &
test_pid=$!
for _ in $(seq 1 300); do
  [ -s "$mark" ] && break
  if ! kill -0 "$test_pid" 2>/dev/null; then
    wait "$test_pid" && status=0 || status=$?
    if [ "$status" -eq 77 ]; then
      head -n 1 "$log"
      exit 77
    fi
    echo "slurm kill test: the Slurm test ended ($status) before its cluster came up:" >&2
    cat "$log" >&2
    exit 1
  fi
  sleep 0.1
done
cluster=$(cat "$mark")
conf="$cluster/slurm.conf"  # passed per command, not exported: the cluster's stop kills what carries it
daemons=""
for name in munged slurmctld slurmd; do daemons="$daemons $(cat "$cluster/$name.pid")"; done
# Kill while the array runs (its tasks are the cluster's processes too).
running=0
for _ in $(seq 1 300); do
  running=$(SLURM_CONF=$conf squeue -h -t R 2>/dev/null | wc -l || true)
  [ "$running" -gt 0 ] && break
  sleep 0.1
done
kill -9 -- "-$test_pid"
wait "$test_pid" 2>/dev/null || true

deadline=$((SECONDS + 30))
while [ "$SECONDS" -lt "$deadline" ]; do
  alive=""
  for pid in $daemons; do kill -0 "$pid" 2>/dev/null && alive="$alive $pid"; done
  left=$("$repo/scripts/slurm/local-cluster.sh" pids "$cluster" 2>/dev/null | tr "\n" " " || true)
  left=${left% }
  if [ -z "$alive" ] && [ -z "$left" ]; then
    [ -d "$cluster" ] && rmdir "$cluster" 2>/dev/null || true
    echo "slurm kill test: killed with $running array task(s) running; daemons ($daemons) and jobs gone"
    exit 0
  fi
  sleep 0.2
done
echo "slurm kill test: 30 s after the kill still alive: daemons${alive:- none}; cluster processes: ${left:-none}" >&2
exit 1
