# guarded-arc-rock — guarded motion (Table 2 row 5): a directed 3 m straight ARC with mode
# guarded at a 35 cm rock 1.9 m ahead. Each 1 m step is imaged first; once the rock's
# rover-sized red disc lies under the step, the kernel vetoes the ground's own arc: NO_PATH
# (a Goal error), no motion into it, no hazard contact.
name: guarded-arc-rock
seed: 3
profile: spirit
terrain:
  size_m: [12, 8]
  rock_list:
    - {x: 1.9, y: 0.0, diameter_m: 0.6, height_m: 0.35}
rover: {x: 0, y: 0, heading_deg: 0}
sol: {start: "11:00", tod_limit: "12:00"}
sequence:
  - {cmd: ARC, length_m: 3.0, mode: guarded}
expect:
  outcomes: [goal_error]
  faults: [NO_PATH]
  final_within_m: {x: 0, y: 0, radius_m: 0.1}
  hazard_contacts_max: 0
