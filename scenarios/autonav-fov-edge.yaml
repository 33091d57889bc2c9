# autonav-fov-edge — a 35 cm rock off to the side, seen only at the edge of the NAVCAMs' field of
# view (45 deg) as the rover passes, on the side the goal pulls it toward. The clipping rule
# (conservative minimum at the edge) and the layered maps keep its red disc after it leaves the
# view: the rover does not steer back into it. Zero hazard contacts.
name: autonav-fov-edge
seed: 3
profile: opportunity
terrain:
  size_m: [24, 16]
  rock_list:
    - {x: 3.0, y: 1.6, diameter_m: 0.6, height_m: 0.35}
rover: {x: 0, y: 0, heading_deg: 0}
sol: {start: "11:00", tod_limit: "12:30"}
sequence:
  - {cmd: GO_TO_WAYPOINT, x: 7.0, y: 2.0, tolerance_m: 0.5, mode: autonav, timeout_s: 3000}
expect:
  outcomes: [success]
  faults: []
  final_within_m: {x: 7.0, y: 2.0, radius_m: 0.6}
  hazard_contacts_max: 0
