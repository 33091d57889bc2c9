# autonav-flat-8m — autonav (Spirit, front HAZCAMs) across flat, rock-free ground to a goal 8 m
# ahead: every step imaged, assessed and voted; the map proves the straight path safe and the
# rover drives it. Zero hazard contacts.
name: autonav-flat-8m
seed: 3
profile: spirit
params: {nav.lookahead_m: 1.5}
terrain:
  size_m: [20, 10]
rover: {x: 0, y: 0, heading_deg: 0}
sol: {start: "11:00", tod_limit: "12:30"}
sequence:
  - {cmd: GO_TO_WAYPOINT, x: 8, y: 0, tolerance_m: 0.5, mode: autonav, timeout_s: 3000}
expect:
  outcomes: [success]
  faults: []
  final_within_m: {x: 8, y: 0, radius_m: 0.6}
  hazard_contacts_max: 0
