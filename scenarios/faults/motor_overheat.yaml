# motor_overheat — a drive motor overheats mid-drive; MOT stops the drive
# (Table 1: MOT, a motion error).
name: fault-motor-overheat
seed: 11
profile: spirit
terrain:
  size_m: [12, 8]            # flat, rock-free: x in [-5, 7], y in [-4, 4]
rover: {x: 0, y: 0, heading_deg: 0}
sol: {start: "11:00", tod_limit: "12:00"}
sequence:
  - {cmd: ARC, length_m: 2.0}                 # about 53 s at 3.75 cm/s
faults:
  - {at_s: 20, kind: motor_overheat, target: wheel_rm}
expect:
  outcomes: [motion_error]
  faults: [MOT]
