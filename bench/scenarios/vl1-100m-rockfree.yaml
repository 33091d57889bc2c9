# Drive-speed benchmark: the default scenario's 100 m GO_TO_WAYPOINT on the same 130 x 40 m field,
# with gentle hills but no rocks, so the blind drive (no terrain assessment yet) goes the whole way
# and the timing covers a full 100 m. bench/drive_bench.sh runs it next to the default.
name: vl1-100m-rockfree
seed: 7
profile: spirit
terrain:
  size_m: [130, 40]
  hills:
    - {x: 30, y: 4, radius_m: 8, height_m: 0.4}
    - {x: 65, y: -3, radius_m: 10, height_m: -0.3}
    - {x: 85, y: 2, radius_m: 6, height_m: 0.25}
rover: {x: 0, y: 0, heading_deg: 0}
sol: {start: "11:00", tod_limit: "15:30"}
sequence:
  - {cmd: GO_TO_WAYPOINT, x: 100, y: 0, tolerance_m: 1.0, mode: blind_goto, timeout_s: 20000}
expect:
  outcomes: [success]
  faults: []
  final_within_m: {x: 100, y: 0, radius_m: 2.0}
