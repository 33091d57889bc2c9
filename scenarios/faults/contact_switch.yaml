# contact_switch — a body contact switch closes mid-drive (Table 1: CSW, "motion was stopped due
# to contact switch", a motion error).
name: fault-contact-switch
seed: 11
profile: spirit
terrain:
  size_m: [12, 8]            # flat, rock-free: x in [-5, 7], y in [-4, 4]
rover: {x: 0, y: 0, heading_deg: 0}
sol: {start: "11:00", tod_limit: "12:00"}
sequence:
  - {cmd: ARC, length_m: 2.0}                 # about 53 s at 3.75 cm/s
faults:
  - {at_s: 20, kind: contact_switch}
expect:
  outcomes: [motion_error]
  faults: [CSW]
