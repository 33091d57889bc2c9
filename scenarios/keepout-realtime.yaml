# keepout-realtime — a keep-out zone uplinked in real time onto the rest of a running arc
# (kernel/README.md "Decisions": the kernel stops the arc in the step the zone arrives and ends it
# with NO_PATH, a Goal error: the rover is safe, the commanded path no longer is).
#
# The straight 3 m arc takes about 80 s at 3.75 cm/s; 40 s in, with about 1.5 m driven, the ground
# uplinks a zone of radius 0.3 m centred 3.4 m ahead of the start. The rest of the arc (1.5 m more)
# would bring the rover's swept disc (rover_disc_radius_m + keepout_margin_m) within 0.4 m of the
# zone's centre, and its solar panel into the zone. The kernel before issue 8 accepted the zone
# and drove on (one keep-out entry).
name: keepout-realtime
seed: 8
profile: spirit
terrain:
  size_m: [12, 8]
rover: {x: 0, y: 0, heading_deg: 0}
sol: {start: "11:00", tod_limit: "12:00"}
sequence:
  - {cmd: ARC, length_m: 3.0, mode: directed}
realtime:
  - {at_s: 40, cmd: KEEPOUT, add: [{x: 3.4, y: 0.0, radius_m: 0.3}]}
expect:
  outcomes: [goal_error]
  faults: [NO_PATH]
  final_within_m: {x: 1.5, y: 0, radius_m: 0.2}   # stopped where the zone arrived
  keepout_entries_max: 0
