# autonav-tall-thin-rock — a tall thin rock (12 cm wide, 45 cm high: paper, "Tall Thin Obstacles") straight between
# the rover and its goal on flat ground. Autonav with Opportunity's NAVCAMs (Table 3: 1.2-10 m):
# its mean + k·sigma makes the cell a step, GESTALT marks a rover-sized red disc around it, the straight arcs are voted 0 and the
# rover steers round it to the goal; the ground truth (FCL) sees no hazard contact. (Spirit's
# simulated HAZCAMs see too short for this: autonomy/README.md, "Autonav".)
name: autonav-tall-thin-rock
seed: 3
profile: opportunity
terrain:
  size_m: [24, 14]
  rock_list:
    - {x: 3.5, y: 0.0, diameter_m: 0.12, height_m: 0.45}
rover: {x: 0, y: 0, heading_deg: 0}
sol: {start: "11:00", tod_limit: "12:30"}
sequence:
  - {cmd: GO_TO_WAYPOINT, x: 7.5, y: 0, tolerance_m: 0.5, mode: autonav, timeout_s: 3000}
expect:
  outcomes: [success]
  faults: []
  final_within_m: {x: 7.5, y: 0, radius_m: 0.6}
  hazard_contacts_max: 0
