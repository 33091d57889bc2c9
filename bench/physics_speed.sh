#!/usr/bin/env bash
# physics_speed.sh — how fast the simulated rover runs: real-time factor, physics cost per step
# and per simulated second, and drives per hour per core, of whole `rover drive` runs, optionally
# side by side with a reference binary in the same run (A B A B …, so a drift of the machine's
# speed during the run affects both alike), as ratios pair by pair.
#
#   bench/physics_speed.sh [-n RUNS] [-s SCENARIO] [-b REFERENCE_ROVER] [ROVER] [-- ROVER_ARGS…]
#
#   ROVER       the binary measured (default: build/default/apps/rover/rover)
#   -b REF      a reference binary (e.g. a build of main copied to /tmp), run alternately
#   -s FILE     the scenario (default: none, the built-in default drive: 100 m blind
#               GO_TO_WAYPOINT across VL-I terrain)
#   -n RUNS     runs of each binary (default 3); medians are printed, and every pair's ratio
#   ROVER_ARGS  passed to ROVER only (e.g. --param sim.dt_s=0.0041666666666666667 for a
#               reference-step run)
#
# Each run is pinned to one core (taskset -c 0 when available) and writes report.json into a
# temporary directory; the figures come from its `timing` block: sim_time_s, wall_time_s,
# physics_wall_s, physics_steps. "physics ms per sim s" compares runs whose time steps differ.
# Wall time is CPU-bound but the machine may be shared: read the medians and the ratios, and the
# spread (min–max) of the pairs. Where /usr/bin/time exists, each run's CPU time (user + sys of the
# whole process, terrain and start-up included) is measured too and gives a second real-time
# factor, "by CPU time", which waiting for a busy core does not lower. Never fails on time.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
runs=3
scenario=()
reference=""
while getopts "n:s:b:" opt; do
  case "$opt" in
    n) runs="$OPTARG" ;;
    s) scenario=("$OPTARG") ;;
    b) reference="$OPTARG" ;;
    *) echo "usage: $0 [-n RUNS] [-s SCENARIO] [-b REFERENCE_ROVER] [ROVER] [-- ROVER_ARGS...]" >&2; exit 2 ;;
  esac
done
shift $((OPTIND - 1))
rover="$here/build/default/apps/rover/rover"
if [[ $# -gt 0 && "$1" != "--" ]]; then rover="$1"; shift; fi
[[ $# -gt 0 && "$1" == "--" ]] && shift
extra=("$@")
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
pin=()
command -v taskset >/dev/null && pin=(taskset -c 0)
timer=()
[[ -x /usr/bin/time ]] && timer=(/usr/bin/time -f "%U %S" -o)

one() {  # label binary [args...] -> prints one JSON line of figures
  local label="$1" bin="$2"; shift 2
  local dir="$out/$label"
  rm -rf "$dir" "$dir.cpu"
  local timed=()
  [[ ${#timer[@]} -gt 0 ]] && timed=("${timer[@]}" "$dir.cpu")
  "${timed[@]}" "${pin[@]}" "$bin" drive "${scenario[@]}" "$@" --quiet --out "$dir" >/dev/null 2>&1 || true
  python3 - "$dir/report.json" "$dir.cpu" <<'PY'
import json, os, sys
r = json.load(open(sys.argv[1])); t = r["timing"]; d = r["drive"]
c = r["commands"][0] if r["commands"] else {}
cpu = sum(float(x) for x in open(sys.argv[2]).read().split()[-2:]) if os.path.exists(sys.argv[2]) else 0.0
print(json.dumps({"sim": t["sim_time_s"], "wall": t["wall_time_s"], "cpu": cpu, "phys": t["physics_wall_s"],
                  "steps": t["physics_steps"], "dist": d["true_distance_m"],
                  "outcome": (c.get("outcome") or "") + ("/" + c["fault"] if c.get("fault") else "")}))
PY
}

python_summary() {
  python3 - "$@" <<'PY'
import json, statistics as st, sys
label, lines = sys.argv[1], [json.loads(l) for l in sys.argv[2:]]
rtf = [l["sim"] / l["wall"] for l in lines]
us = [1e6 * l["phys"] / max(l["steps"], 1) for l in lines]
mps = [1e3 * l["phys"] / l["sim"] for l in lines]
dph = [3600.0 / l["wall"] for l in lines]
def f(xs, p=1): return f"{st.median(xs):.{p}f} ({min(xs):.{p}f}-{max(xs):.{p}f})"
l0 = lines[0]
print(f"{label:<10} drive: {l0['dist']:.1f} m true, {l0['sim']:.0f} s simulated, {l0['steps']} steps, {l0['outcome']}")
print(f"{'':<10} real-time factor {f(rtf)}x   physics {f(us)} us/step = {f(mps)} ms per sim s   "
      f"drives/hour/core {f(dph)}")
if all(l["cpu"] > 0 for l in lines):
    print(f"{'':<10} by CPU time: real-time factor {f([l['sim'] / l['cpu'] for l in lines])}x   "
          f"drives/hour/core {f([3600.0 / l['cpu'] for l in lines])}")
PY
}

a_lines=(); b_lines=()
for ((i = 0; i < runs; ++i)); do
  a_lines+=("$(one "a$i" "$rover" "${extra[@]}")")
  if [[ -n "$reference" ]]; then b_lines+=("$(one "b$i" "$reference")"); fi
done
python_summary "measured" "${a_lines[@]}"
if [[ -n "$reference" ]]; then
  python_summary "reference" "${b_lines[@]}"
  python3 - "${#a_lines[@]}" "${a_lines[@]}" "${b_lines[@]}" <<'PY'
import json, statistics as st, sys
n = int(sys.argv[1]); a = [json.loads(l) for l in sys.argv[2:2 + n]]; b = [json.loads(l) for l in sys.argv[2 + n:]]
rtf = [(x["sim"] / x["wall"]) / (y["sim"] / y["wall"]) for x, y in zip(a, b)]
phys = [(y["phys"] / y["sim"]) / (x["phys"] / x["sim"]) for x, y in zip(a, b)]
print(f"ratio      real-time factor measured/reference {st.median(rtf):.2f}x ({min(rtf):.2f}-{max(rtf):.2f}); "
      f"physics per simulated second reference/measured {st.median(phys):.2f}x ({min(phys):.2f}-{max(phys):.2f})")
if all(x["cpu"] > 0 and y["cpu"] > 0 for x, y in zip(a, b)):
    cpu = [(x["sim"] / x["cpu"]) / (y["sim"] / y["cpu"]) for x, y in zip(a, b)]
    print(f"ratio      real-time factor by CPU time measured/reference {st.median(cpu):.2f}x ({min(cpu):.2f}-{max(cpu):.2f})")
PY
fi
