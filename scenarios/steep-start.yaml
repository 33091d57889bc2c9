# steep-start — the rover starts on a 45 deg slope, steeper than its wheels hold (friction angle
# atan 0.8 = 38.7 deg): it slides. The run goes on (a start the simulator cannot settle is not an
# error); the kernel sees the tilt before any motion and the first command ends in TILT (Motion
# error). The report shows the slide: true distance without odometry.
name: steep-start
seed: 4
profile: spirit
terrain:
  size_m: [20, 8]
  origin: [-15, -4]
  slope_deg: 45
rover: {x: 0, y: 0, heading_deg: 0}
sol: {start: "11:00", tod_limit: "12:00"}
sequence:
  - {cmd: ARC, length_m: 1.0}
expect:
  outcomes: [motion_error]
  faults: [TILT]
