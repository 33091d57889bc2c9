# blind-goto-20m — GO_TO_WAYPOINT with path selection only (Table 2's "blind goto") to a goal
# 20 m away on rock-free, flat ground. The rover should arrive within the 0.5 m tolerance (on
# its own estimate; the true position may differ by odometry error, hence 1.0 m below).
name: blind-goto-20m
seed: 2
profile: spirit
terrain:
  size_m: [30, 12]           # x in [-5, 25]
  rocks: {model: golombek-rapp, k: 0}   # k = 0: no rocks
rover: {x: 0, y: 0, heading_deg: 0}
sol: {start: "11:00", tod_limit: "13:00"}
sequence:
  # 20 m at 3.75 cm/s is about 9 minutes of driving.
  - {cmd: GO_TO_WAYPOINT, x: 20, y: 0, tolerance_m: 0.5, mode: blind_goto, timeout_s: 3600}
expect:
  outcomes: [success]
  faults: []
  final_within_m: {x: 20, y: 0, radius_m: 1.0}
  hazard_contacts_max: 0
