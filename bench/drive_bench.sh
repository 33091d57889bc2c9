#!/usr/bin/env bash
# drive_bench.sh — whole-drive speed: wall time and real-time factor of `rover drive` on one core.
#
#   bench/drive_bench.sh [ROVER_BINARY]     (default: build/default/apps/rover/rover)
#
# Runs, each pinned to one core (taskset -c 0 when available):
#   1. the built-in default (100 m GO_TO_WAYPOINT over VL-I terrain, k = 0.07; blind, so it stops
#      where it meets a hazard — see README);
#   2. bench/scenarios/vl1-100m-rockfree.yaml (the same 100 m on hilly, rock-free ground, so the
#      timing covers the full 100 m), at height-field resolutions 5, 10 (default) and 20 cm.
# Prints one line per run from report.json: simulated time, wall time, real-time factor, and where
# the wall time went (physics, ground truth, flight software). Never fails on time.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
rover="${1:-$here/build/default/apps/rover/rover}"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
pin=()
command -v taskset >/dev/null && pin=(taskset -c 0)

run() {
  local label="$1"; shift
  "${pin[@]}" "$rover" drive "$@" --quiet --out "$out/$label" >/dev/null || true
  python3 - "$out/$label/report.json" "$label" <<'PY'
import json, sys
r = json.load(open(sys.argv[1])); t = r["timing"]; d = r["drive"]
print(f'{sys.argv[2]:<24} true {d["true_distance_m"]:7.1f} m  sim {t["sim_time_s"]:7.0f} s  '
      f'wall {t["wall_time_s"]:6.1f} s  RTF {t["real_time_factor"]:6.1f}x  '
      f'physics {t["physics_wall_s"]:5.1f} s  truth {t["ground_truth_wall_s"]:4.1f} s  '
      f'fsw {t["flight_software_wall_s"]:4.1f} s  steps {t["physics_steps"]}  '
      f'({1e6 * t["physics_wall_s"] / max(t["physics_steps"], 1):.0f} us/step)')
PY
}

run default
for res in 0.05 0.1 0.2; do
  run "rockfree-hf${res}" "$here/bench/scenarios/vl1-100m-rockfree.yaml" --param "sim.heightfield_m=$res"
done
