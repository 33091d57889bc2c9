#!/usr/bin/env bash
# campaign_throughput.sh — what `rover campaign` costs per drive, side by side with the same
# drives run one by one by `rover drive` (the reference), and the speed-up from --jobs 1 to
# --jobs 2 (README "Campaigns", "Throughput").
#
#   bench/campaign_throughput.sh [-n RUNS] [-s SCENARIO] [ROVER]
#
#   -n RUNS     runs of the campaign (default 4): run i has seed run_seed(base, i)
#   -s FILE     the scenario (default scenarios/default.yaml: the default drive)
#   ROVER       the binary (default build/default/apps/rover/rover)
#
# Prints, from /usr/bin/time (user + sys of every process: workers included):
#   - CPU seconds per drive for `rover campaign --jobs 1` and for `rover drive --seed S` of the
#     same seeds, and their ratio (the campaign's own per-run cost: fork, monitors, the line);
#   - the process start alone (`rover --version`: loading the shared libraries), and a run's
#     start-up inside a process (`rover check` − that: terrain, Bullet world, FCL, 1 s settle, one
#     cycle) as a share of a campaign drive's CPU time (campaign workers are forked, so they pay
#     the start-up but not the process start, which `rover drive` pays per run);
#   - drives per hour per core (3600 / CPU s per drive) and the real-time factor by CPU time;
#   - wall time of --jobs 1 and --jobs 2 and the speed-up, with the load average beside it: on a
#     shared machine the wall figures say more about the neighbours than about the campaign.
# Never fails on time.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
runs=4
scenario="$here/scenarios/default.yaml"
while getopts "n:s:" opt; do
  case "$opt" in
    n) runs=$OPTARG ;;
    s) scenario=$OPTARG ;;
    *) echo "usage: $0 [-n RUNS] [-s SCENARIO] [ROVER]" >&2; exit 2 ;;
  esac
done
shift $((OPTIND - 1))
rover=${1:-$here/build/default/apps/rover/rover}
work=$(mktemp -d "${TMPDIR:-/tmp}/campaign_throughput.XXXXXX")
trap 'rm -rf "$work"' EXIT

cpu_of() { awk '/User time/ {u=$4} /System time/ {s=$4} END {printf "%.3f", u + s}' "$1"; }
wall_of() { awk -F': ' '/Elapsed/ {n=split($2, p, ":"); w=0; for (i=1;i<=n;i++) w = w*60 + p[i]; printf "%.3f", w}' "$1"; }

echo "scenario $(basename "$scenario"), $runs runs; load average: $(cut -d' ' -f1-3 /proc/loadavg)"
/usr/bin/time -v "$rover" campaign "$scenario" --runs "$runs" --jobs 1 --quiet --out "$work/j1" >/dev/null 2>"$work/j1.time" || true
l1=$(cut -d' ' -f1 /proc/loadavg)
/usr/bin/time -v "$rover" campaign "$scenario" --runs "$runs" --jobs 2 --quiet --out "$work/j2" >/dev/null 2>"$work/j2.time" || true
l2=$(cut -d' ' -f1 /proc/loadavg)
drive_cpu=0
sim_total=0
for seed in $(python3 -c "import json,sys; [print(json.loads(l)['seed']) for l in open(sys.argv[1])]" "$work/j1/runs.jsonl"); do
  /usr/bin/time -v "$rover" drive "$scenario" --seed "$seed" --quiet --out "$work/d" >/dev/null 2>"$work/d.time" || true
  drive_cpu=$(awk -v a="$drive_cpu" -v b="$(cpu_of "$work/d.time")" 'BEGIN {printf "%.3f", a + b}')
done
sim_total=$(python3 -c "import json,sys; print(sum(json.loads(l)['sim_s'] for l in open(sys.argv[1])))" "$work/j1/runs.jsonl")
/usr/bin/time -v "$rover" check "$scenario" >/dev/null 2>"$work/c.time" || true
/usr/bin/time -v "$rover" --version >/dev/null 2>"$work/v.time" || true
c1=$(cpu_of "$work/j1.time")
awk -v runs="$runs" -v c1="$c1" -v c2="$(cpu_of "$work/j2.time")" -v d="$drive_cpu" -v chk="$(cpu_of "$work/c.time")" -v ver="$(cpu_of "$work/v.time")" \
    -v w1="$(wall_of "$work/j1.time")" -v w2="$(wall_of "$work/j2.time")" -v sim="$sim_total" -v l1="$l1" -v l2="$l2" 'BEGIN {
  printf "CPU s per drive:   campaign --jobs 1 %.3f   rover drive (reference) %.3f   ratio %.3f\n", c1 / runs, d / runs, c1 / d
  printf "CPU s per drive:   campaign --jobs 2 %.3f\n", c2 / runs
  printf "process start (rover --version) %.3f CPU s; a run'"'"'s start-up inside a process (rover check - that) %.3f CPU s = %.1f %% of a campaign drive\n", ver, chk - ver, 100 * (chk - ver) / (c1 / runs)
  printf "drives per hour per core: %.0f (campaign), %.0f (rover drive); real-time factor by CPU time %.0fx\n", 3600 * runs / c1, 3600 * runs / d, sim / c1
  printf "wall: --jobs 1 %.2f s (load %s), --jobs 2 %.2f s (load %s), speed-up %.2fx\n", w1, l1, w2, l2, w1 / w2
}'
