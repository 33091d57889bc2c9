# campaign-faults — a short blind drive over sparse rocks (k = 0.03) for `rover campaign`: each run draws
# a random fault schedule from the campaign: block (README "rover campaign"), so the run monitors
# see Motion errors latch and clear, Goal errors end commands, and motors stop on breaches.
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
  - {cmd: GO_TO_WAYPOINT, x: 8, y: 0, tolerance_m: 0.5, mode: blind_goto, timeout_s: 600}
# The plain drive (seed 12, no drawn faults): the first waypoint is reached; a wheel climbing a
# rock on the way to the second stops the drive on SUSPENSION at ~7.4 m.
expect:
  outcomes: [success, success, motion_error]
  faults: [SUSPENSION]
campaign:
  faults:
    rate_per_hour: 30        # mean 1.5 onsets in the 180 s window
    window_s: [5, 185]
    max_count: 4
    kinds:
      - {kind: motor_stall, targets: [wheel_lf, wheel_rm, steer_rr], duration_s: [5, 40]}
      - {kind: motor_overheat, targets: [wheel_rr], duration_s: [5, 40]}
      - {kind: imu_spike, magnitude: [35, 60]}
      - {kind: contact_switch, duration_s: [1, 10]}
      - {kind: arb_rescind, duration_s: [5, 30]}
      - {kind: sw_disable, duration_s: [5, 30]}
