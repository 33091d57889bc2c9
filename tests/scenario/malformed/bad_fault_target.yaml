# malformed: no such motor -> line 8
name: bad-fault-target
terrain:
  size_m: [10, 10]
sequence:
  - {cmd: ARC, length_m: 1}
faults:
  - {at_s: 5, kind: motor_stall, target: wheel_xx}
