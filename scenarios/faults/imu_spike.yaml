# imu_spike — a single spike in the IMU's attitude (magnitude in degrees of tilt) mid-drive.
#
# DECISION (believed): the spike is read as an excessive tilt, so the reactive check trips
# (Table 1: TILT, "excessive or unknown tilt during drive", a motion error). 40 deg is above the
# default tilt_limit_deg of 30.
name: fault-imu-spike
seed: 11
profile: spirit
terrain:
  size_m: [12, 8]            # flat, rock-free: x in [-5, 7], y in [-4, 4]
rover: {x: 0, y: 0, heading_deg: 0}
sol: {start: "11:00", tod_limit: "12:00"}
sequence:
  - {cmd: ARC, length_m: 2.0}                 # about 53 s at 3.75 cm/s
faults:
  - {at_s: 20, kind: imu_spike, magnitude: 40, duration_s: 0.5}
expect:
  outcomes: [motion_error]
  faults: [TILT]
