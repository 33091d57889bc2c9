# arb_rescind — the arbiter rescinds the mobility resource mid-drive, e.g. for a comm pass
# (Table 1: ARB, a goal error).
name: fault-arb-rescind
seed: 11
profile: spirit
terrain:
  size_m: [12, 8]            # flat, rock-free: x in [-5, 7], y in [-4, 4]
rover: {x: 0, y: 0, heading_deg: 0}
sol: {start: "11:00", tod_limit: "12:00"}
sequence:
  - {cmd: ARC, length_m: 2.0}                 # about 53 s at 3.75 cm/s
faults:
  - {at_s: 20, kind: arb_rescind}
expect:
  outcomes: [goal_error]
  faults: [ARB]
