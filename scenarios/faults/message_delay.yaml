# message_delay — NAV's path-selection proposals to MOBM (route `NAV->MOBM`) are delayed by
# `magnitude` seconds.
#
# DECISION: the GO_TO_WAYPOINT waits for a proposal that arrives only after the command's own
# timeout_s, so the command times out: Table 1 WAYPT_TIMEOUT, a goal error. (Nothing is moving
# while it waits, so no step timeout runs.)
name: fault-message-delay
seed: 11
profile: spirit
terrain:
  size_m: [12, 8]            # flat, rock-free: x in [-5, 7], y in [-4, 4]
rover: {x: 0, y: 0, heading_deg: 0}
sol: {start: "11:00", tod_limit: "12:00"}
sequence:
  - {cmd: GO_TO_WAYPOINT, x: 2.0, y: 0.0, tolerance_m: 0.5, mode: blind_goto, timeout_s: 120}
faults:
  - {at_s: 0, kind: message_delay, target: NAV->MOBM, magnitude: 600}
expect:
  outcomes: [goal_error]
  faults: [WAYPT_TIMEOUT]
