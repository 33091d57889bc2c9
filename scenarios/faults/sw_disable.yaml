# sw_disable — the mobility software enable is withdrawn mid-drive. Table 1 has no type for it;
# this project types it STOPPED ("STOP_DRIVING or a shutdown command", a goal error), as
# kernel/README.md "Decisions" says. (A command *started* while disabled is vetoed instead.)
name: fault-sw-disable
seed: 11
profile: spirit
terrain:
  size_m: [12, 8]            # flat, rock-free: x in [-5, 7], y in [-4, 4]
rover: {x: 0, y: 0, heading_deg: 0}
sol: {start: "11:00", tod_limit: "12:00"}
sequence:
  - {cmd: ARC, length_m: 2.0}                 # about 53 s at 3.75 cm/s
faults:
  - {at_s: 20, kind: sw_disable}
expect:
  outcomes: [goal_error]
  faults: [STOPPED]
