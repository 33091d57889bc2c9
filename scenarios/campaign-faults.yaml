# campaign-faults — a short drive over sparse rocks (k = 0.03) for `rover campaign`: a blind leg, a
# steering calibration, and a Visodom leg that takes NAVCAM pairs at every step. Each run draws a
# random fault schedule from the campaign: block (README "rover campaign") — every fault kind of
# SPEC.md, so the run monitors see Motion errors latch and clear, Goal errors end commands, motors
# stop on breaches, and each kind judged by its own rule (fault_typing: cameras when an image is
# requested, the IMU when the rover drives, a bad pot in CAL_STEERING and while steering, the
# message routes by the timeouts).
# A plain `rover drive` ignores the campaign: block; `rover drive --campaign-faults --seed S`
# replays run S's schedule exactly.
name: campaign-faults
seed: 12
profile: spirit
terrain:
  size_m: [20, 12]           # x in [-5, 15]
  rocks: {model: golombek-rapp, k: 0.03}
rover: {x: 0, y: 0, heading_deg: 0}
sol: {start: "11:00", tod_limit: "12:00"}
sequence:
  - {cmd: GO_TO_WAYPOINT, x: 4, y: 0, tolerance_m: 0.5, mode: blind_goto, timeout_s: 600}
  - {cmd: CLEAR_MOTION_ERROR}
  - {cmd: CAL_STEERING}
  - {cmd: GO_TO_WAYPOINT, x: 8, y: 0, tolerance_m: 0.5, mode: visodom_goto, timeout_s: 600}
# The plain drive (seed 12, no drawn faults): the first waypoint is reached (~108 s), CAL_STEERING
# succeeds (~10 s); a wheel climbing a rock on the way to the second stops the drive on SUSPENSION
# at ~7.4 m.
expect:
  outcomes: [success, success, success, motion_error]
  faults: [SUSPENSION]
campaign:
  faults:
    rate_per_hour: 40        # mean 2.5 onsets in the 225 s window
    window_s: [5, 230]
    max_count: 4
    kinds:
      - {kind: motor_stall, targets: [wheel_lf, wheel_rm, steer_rr], duration_s: [5, 40]}
      - {kind: motor_overheat, targets: [wheel_rr], duration_s: [5, 40]}
      - {kind: imu_spike, magnitude: [35, 60]}
      - {kind: contact_switch, duration_s: [1, 10]}
      - {kind: arb_rescind, duration_s: [5, 30]}
      - {kind: sw_disable, duration_s: [5, 30]}
      - {kind: camera_fail, targets: [navcam, front_hazcam], duration_s: [5, 60]}
      - {kind: image_corrupt, targets: [navcam], duration_s: [1, 30]}
      - {kind: imu_dropout, duration_s: [0.2, 20]}    # below and above sapp.imu_timeout_s (0.5 s)
      - {kind: imu_bias, magnitude: [0.05, 0.5]}
      - {kind: message_loss, targets: [DRIVE->KRN, NAV->MOBM], duration_s: [5, 60]}
      - {kind: message_delay, targets: [NAV->MOBM, DRIVE->KRN], duration_s: [5, 60], magnitude: [0.5, 20]}
      - {kind: pot_bad, targets: [steer_lf], duration_s: [10, 200]}
