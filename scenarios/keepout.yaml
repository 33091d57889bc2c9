# keepout — a ground keep-out zone across a commanded arc: the kernel vetoes the arc (outcome
# `vetoed`, no fault: nothing moved and nothing broke; kernel/README.md "Decisions").
#
# The zone (radius 0.5 m, centred 2 m ahead) lies on the straight 3 m arc's path; the rover's
# swept disc (rover_disc_radius_m + keepout_margin_m) would enter it.
name: keepout
seed: 6
profile: spirit
terrain:
  size_m: [12, 8]
rover: {x: 0, y: 0, heading_deg: 0}
sol: {start: "11:00", tod_limit: "12:00"}
sequence:
  - {cmd: KEEPOUT, add: [{x: 2.0, y: 0.0, radius_m: 0.5}]}
  - {cmd: ARC, length_m: 3.0, mode: directed}
expect:
  outcomes: [success, vetoed]
  faults: []
  final_within_m: {x: 0, y: 0, radius_m: 0.1}   # the rover never moved
  keepout_entries_max: 0
