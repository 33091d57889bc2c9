#!/usr/bin/env bash
# autonav_seeds.sh — the paper's design measure (§5): the VL-I 100 m drive in autonav (the
# built-in default: Spirit, front HAZCAMs) on N seeds, and the same terrain and goal driven
# blind_goto beside it. A benchmark, not a test: it prints, it never fails.
#
#   bench/autonav_seeds.sh [SEEDS] [ROVER_BINARY]      (default: 20 seeds, 1..20)
#
# Per seed and mode: outcome, true distance, hazard contacts (FCL ground truth), sim time, wall
# time; then per mode: success rate (goal reached), seeds with zero contacts, mean distance,
# m/h of simulated time, mean real-time factor, and the autonav stage times per step.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
seeds="${1:-20}"
rover="${2:-$here/build/default/apps/rover/rover}"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
sed 's/mode: autonav/mode: blind_goto/; s/^name: vl1-autonav-100m/name: vl1-blind-100m/' \
  "$here/scenarios/default.yaml" > "$out/blind.yaml"
for seed in $(seq 1 "$seeds"); do
  "$rover" drive --seed "$seed" --quiet --out "$out/autonav-$seed" >/dev/null || true
  "$rover" drive "$out/blind.yaml" --seed "$seed" --quiet --out "$out/blind-$seed" >/dev/null || true
done
python3 - "$out" "$seeds" <<'PY'
import json, sys
out, n = sys.argv[1], int(sys.argv[2])
for mode in ("autonav", "blind"):
    rows = []
    for s in range(1, n + 1):
        r = json.load(open(f"{out}/{mode}-{s}/report.json"))
        c = r["commands"][0]; d = r["drive"]; t = r["timing"]; nav = r["nav"]
        rows.append((s, c["outcome"], c["fault"], d["true_distance_m"], r["safety"]["hazard_contacts"],
                     t["sim_time_s"], t["wall_time_s"], t["real_time_factor"], d["steps"], nav, t))
        print(f'{mode:<8} seed {s:3d}  {c["outcome"]:<12} {str(c["fault"]):<12} {d["true_distance_m"]:6.1f} m  '
              f'contacts {r["safety"]["hazard_contacts"]:3d}  sim {t["sim_time_s"]:7.0f} s  wall {t["wall_time_s"]:6.1f} s')
    ok = sum(1 for r in rows if r[1] == "success")
    clean = sum(1 for r in rows if r[4] == 0)
    dist = sum(r[3] for r in rows); sim = sum(r[5] for r in rows); steps = sum(r[8] for r in rows)
    print(f'== {mode}: success {ok}/{n}, zero contacts {clean}/{n}, contacts {sum(r[4] for r in rows)}, '
          f'mean distance {dist / n:.1f} m, {3600 * dist / max(sim, 1e-9):.1f} m/h of sim time, '
          f'mean RTF {sum(r[7] for r in rows) / n:.0f}x')
    if mode == "autonav":
        pairs = sum(r[9]["stereo_pairs_processed"] for r in rows)
        st = sum(r[10]["stereo_wall_s"] for r in rows); ge = sum(r[10]["gestalt_wall_s"] for r in rows)
        ps = sum(r[10]["path_selection_wall_s"] for r in rows); re = sum(r[10]["render_wall_s"] for r in rows)
        if pairs:
            print(f'   per pair (wall): stereo {1e3 * st / pairs:.2f} ms, GESTALT {1e3 * ge / pairs:.2f} ms, '
                  f'path selection {1e3 * ps / pairs:.2f} ms, render (2 images) {1e3 * re / pairs:.1f} ms; '
                  f'{sum(r[9]["mean_xyz_points_per_pair"] for r in rows) / n:.0f} XYZ points per pair')
PY
