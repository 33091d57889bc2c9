# slope-25 — a 2 m ARC straight up a uniform 25 deg slope. It completes; the wheels slip about
# 11 % (DRIVE's slip table: 14 % at 25 deg), so the rover ends 1.77 m up the slope (1.61 m
# horizontally) while its odometry says 2 m.
name: slope-25
seed: 4
profile: spirit
terrain:
  size_m: [12, 8]
  slope_deg: 25
rover: {x: 0, y: 0, heading_deg: 0}
sol: {start: "11:00", tod_limit: "12:00"}
sequence:
  - {cmd: ARC, length_m: 2.0}
expect:
  outcomes: [success]
  faults: []
  final_within_m: {x: 1.61, y: 0, radius_m: 0.05}
