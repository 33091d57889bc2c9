# autonav-mound — a low "pitcher's mound" (30 cm high over 5 m) straight between the rover and
# its goal. The Extended Mission's WEB-sized step discs see no step on it, so autonav climbs it
# rather than going round: the rover ends at the goal having driven (nearly) straight.
name: autonav-mound
seed: 3
profile: opportunity
terrain:
  size_m: [24, 14]
  hills:
    - {x: 4.0, y: 0.0, radius_m: 2.5, height_m: 0.3}
rover: {x: 0, y: 0, heading_deg: 0}
sol: {start: "11:00", tod_limit: "12:30"}
sequence:
  - {cmd: GO_TO_WAYPOINT, x: 8, y: 0, tolerance_m: 0.5, mode: autonav, timeout_s: 3000}
expect:
  outcomes: [success]
  faults: []
  final_within_m: {x: 8, y: 0, radius_m: 0.6}
  hazard_contacts_max: 0
