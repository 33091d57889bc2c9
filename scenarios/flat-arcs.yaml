# flat-arcs — the four basic directed primitives on flat, rock-free ground.
#
# Straight 2 m, a left arc of radius 2 m for 1 m of path, a turn in place by +90 deg (left), then
# backing up 1 m. Nothing should go wrong: every command succeeds and no fault is raised.
#
# Where the rover should end (ideal kinematics, heading counter-clockwise from +x):
#   after 2 m straight:           (2, 0), heading 0
#   arc r = 2 m, 1 m long:        turns 0.5 rad about (2, 2) -> (2.959, 0.245), heading 0.5 rad
#   turn in place +90 deg:        heading 2.071 rad
#   back up 1 m:                  (3.438, -0.633)
name: flat-arcs
seed: 1
profile: spirit
terrain:
  size_m: [12, 8]            # x in [-5, 7], y in [-4, 4] around the start
rover: {x: 0, y: 0, heading_deg: 0}
sol: {start: "11:00", tod_limit: "12:00"}
sequence:
  - {cmd: ARC, length_m: 2.0}                          # no radius: straight
  - {cmd: ARC, length_m: 1.0, radius_m: 2.0}           # + radius = left
  - {cmd: TURN_IN_PLACE, by_deg: 90}
  - {cmd: ARC, length_m: -1.0}                         # negative length backs up
expect:
  outcomes: [success, success, success, success]
  faults: []
  final_within_m: {x: 3.438, y: -0.633, radius_m: 0.5}
  hazard_contacts_max: 0
  keepout_entries_max: 0
