# imu_bias — a constant gyro rate bias (magnitude in deg/s) from the start.
#
# DECISION (believed, not from the paper): a bias is not a Table 1 fault. Nothing in the kernel
# can tell a biased rate from a true one; the estimated heading drifts while the wheels, driving
# a directed arc, keep the true path straight. The command succeeds, no fault is raised, and the
# damage shows in report.json's final_pose_estimated / position_error_m, not in kernel.faults.
# The true rover still ends near (2, 0).
name: fault-imu-bias
seed: 11
profile: spirit
terrain:
  size_m: [12, 8]            # flat, rock-free: x in [-5, 7], y in [-4, 4]
rover: {x: 0, y: 0, heading_deg: 0}
sol: {start: "11:00", tod_limit: "12:00"}
sequence:
  - {cmd: ARC, length_m: 2.0}                 # about 53 s at 3.75 cm/s
faults:
  - {at_s: 0, kind: imu_bias, magnitude: 0.2}    # 0.2 deg/s: ~11 deg of heading drift
expect:
  outcomes: [success]
  faults: []
  final_within_m: {x: 2.0, y: 0.0, radius_m: 0.3}
