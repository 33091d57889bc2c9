# park-1h — a parked rover on flat, rock-free ground: a one-hour WAIT. Every motor is idle
# (unpowered; the gear trains are not back-drivable), the rover holds its pose to well under a
# millimetre and draws no current, its odometry does not move, and the simulator does not step
# the world while it rests (tests/drive/mobility_drive_test.cpp checks the telemetry).
name: park-1h
seed: 4
profile: spirit
terrain:
  size_m: [12, 8]
rover: {x: 0, y: 0, heading_deg: 0}
sol: {start: "11:00", tod_limit: "13:00"}
sequence:
  - {cmd: WAIT, duration_s: 3600}
expect:
  outcomes: [success]
  faults: []
  final_within_m: {x: 0, y: 0, radius_m: 0.005}
