# camera_fail — the camera visual odometry uses stops delivering images (Table 1: IMG, a motion
# error). Needs an imaging mode: an ARC in mode visodom images between steps of at most
# max_image_step_m (1 m for Spirit). The camera fails when the first step starts, so the
# images visodom takes after that step cannot be grabbed.
name: fault-camera-fail
seed: 11
profile: spirit
terrain:
  size_m: [12, 8]            # flat, rock-free: x in [-5, 7], y in [-4, 4]
rover: {x: 0, y: 0, heading_deg: 0}
sol: {start: "11:00", tod_limit: "12:00"}
sequence:
  - {cmd: ARC, length_m: 2.0, mode: visodom}
faults:
  - {at_step: 1, kind: camera_fail, target: navcam}
expect:
  outcomes: [motion_error]
  faults: [IMG]
