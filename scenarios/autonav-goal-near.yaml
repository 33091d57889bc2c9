# autonav-goal-near — a goal closer than one step (0.6 m ahead, Table 3 step 1 m): autonav images
# once, path selection shortens the arc to the goal, and the command succeeds after one step.
name: autonav-goal-near
seed: 3
profile: spirit
terrain:
  size_m: [10, 8]
rover: {x: 0, y: 0, heading_deg: 0}
sol: {start: "11:00", tod_limit: "12:00"}
sequence:
  - {cmd: GO_TO_WAYPOINT, x: 0.6, y: 0, tolerance_m: 0.2, mode: autonav, timeout_s: 1000}
expect:
  outcomes: [success]
  faults: []
  final_within_m: {x: 0.6, y: 0, radius_m: 0.25}
  hazard_contacts_max: 0
