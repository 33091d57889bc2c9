# vl1-blind-seed33 — the blind 100 m GO_TO_WAYPOINT across VL-I terrain (k = 0.07) of issue 11,
# seed 33. Blind (no terrain assessment yet), the rover drives into rocks taller than a wheel: the
# ground truth counts those wheel contacts as hazards, and the reactive layer stops the drive
# (SUSPENSION: a bogie folded past 30 deg climbing one) after about 32 m. Before issue 11 the
# same drive stood still at x = 2.9 m for two minutes, its wheels fighting at 0.3 A, and ended
# in DRIVE_TIMEOUT with no contact at all.
name: vl1-blind-seed33
seed: 33
profile: spirit
terrain:
  size_m: [130, 40]
  rocks: {model: golombek-rapp, k: 0.07}
rover: {x: 0, y: 0, heading_deg: 0}
sol: {start: "10:30", tod_limit: "15:30"}
sequence:
  - {cmd: GO_TO_WAYPOINT, x: 100, y: 0, tolerance_m: 1.0, mode: blind_goto, timeout_s: 20000}
expect:
  outcomes: [motion_error]
  faults: [SUSPENSION]
