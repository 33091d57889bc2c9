# autonav-wall — the goal behind a wall of 35 cm rocks 2.3 m ahead, 11 m wide: no safe path. The
# rover images, finds every candidate blocked or leading nowhere, and the command ends with a
# Goal error without touching a rock. Point turns are disabled (nav.point_turns 0): with them the
# rover turns in place toward terrain it has not seen and the limit-cycle check ends it
# (NO_PROGRESS) instead; without them every arc is blocked and NAV says NO_PATH.
name: autonav-wall
seed: 3
profile: opportunity
params: {nav.point_turns: 0}
terrain:
  size_m: [14, 14]
  rock_list:
    - {x: 2.3, y: -5.6, diameter_m: 0.6, height_m: 0.35}
    - {x: 2.3, y: -4.8, diameter_m: 0.6, height_m: 0.35}
    - {x: 2.3, y: -4.0, diameter_m: 0.6, height_m: 0.35}
    - {x: 2.3, y: -3.2, diameter_m: 0.6, height_m: 0.35}
    - {x: 2.3, y: -2.4, diameter_m: 0.6, height_m: 0.35}
    - {x: 2.3, y: -1.6, diameter_m: 0.6, height_m: 0.35}
    - {x: 2.3, y: -0.8, diameter_m: 0.6, height_m: 0.35}
    - {x: 2.3, y: 0.0, diameter_m: 0.6, height_m: 0.35}
    - {x: 2.3, y: 0.8, diameter_m: 0.6, height_m: 0.35}
    - {x: 2.3, y: 1.6, diameter_m: 0.6, height_m: 0.35}
    - {x: 2.3, y: 2.4, diameter_m: 0.6, height_m: 0.35}
    - {x: 2.3, y: 3.2, diameter_m: 0.6, height_m: 0.35}
    - {x: 2.3, y: 4.0, diameter_m: 0.6, height_m: 0.35}
    - {x: 2.3, y: 4.8, diameter_m: 0.6, height_m: 0.35}
    - {x: 2.3, y: 5.6, diameter_m: 0.6, height_m: 0.35}
rover: {x: 0, y: 0, heading_deg: 0}
sol: {start: "11:00", tod_limit: "12:30"}
sequence:
  - {cmd: GO_TO_WAYPOINT, x: 6, y: 0, tolerance_m: 0.5, mode: autonav, timeout_s: 3000}
expect:
  outcomes: [goal_error]
  faults: [NO_PATH]
  hazard_contacts_max: 0
