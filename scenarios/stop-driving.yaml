# stop-driving — a real-time STOP_DRIVING (Table 1: STOPPED, a goal error).
#
# A 3 m arc takes about 80 s at 3.75 cm/s; a STOP_DRIVING arrives 30 s into the sol and is
# executed on receipt, not in sequence order, so the arc ends early with STOPPED.
name: stop-driving
seed: 4
profile: spirit
terrain:
  size_m: [14, 12]
rover: {x: 0, y: 0, heading_deg: 0}
sol: {start: "11:00", tod_limit: "12:00"}
sequence:
  - {cmd: ARC, length_m: 3.0, radius_m: 5.0}
realtime:
  - {at_s: 30, cmd: STOP_DRIVING}
expect:
  outcomes: [goal_error]
  faults: [STOPPED]
  hazard_contacts_max: 0
