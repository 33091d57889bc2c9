# pot_bad — CAL_STEERING with a bad steering potentiometer (Table 1: POT, a goal error).
# pot_bad takes a steering motor as its target (steer_lf, steer_lr, steer_rf, steer_rr).
name: fault-pot-bad
seed: 11
profile: spirit
terrain:
  size_m: [12, 8]            # flat, rock-free: x in [-5, 7], y in [-4, 4]
rover: {x: 0, y: 0, heading_deg: 0}
sol: {start: "11:00", tod_limit: "12:00"}
sequence:
  - {cmd: CAL_STEERING}
faults:
  - {at_s: 0, kind: pot_bad, target: steer_lf}
expect:
  outcomes: [goal_error]
  faults: [POT]
