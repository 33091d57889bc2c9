# message_loss — DRIVE's "primitive done" report to the kernel (route `DRIVE->KRN`) is lost.
#
# DECISION: the kernel never hears that the step ended, so the step runs past its computed step
# timeout (step_timeout_factor x expected duration + step_timeout_margin_s, ~2 minutes for 1 m):
# Table 1 DRIVE_TIMEOUT, "single step timed out", a motion error. The command's own timeout_s is
# set well above that so the step timeout fires first.
name: fault-message-loss
seed: 11
profile: spirit
terrain:
  size_m: [12, 8]            # flat, rock-free: x in [-5, 7], y in [-4, 4]
rover: {x: 0, y: 0, heading_deg: 0}
sol: {start: "11:00", tod_limit: "12:00"}
sequence:
  - {cmd: ARC, length_m: 1.0, timeout_s: 1800}
faults:
  - {at_step: 1, kind: message_loss, target: DRIVE->KRN}
expect:
  outcomes: [motion_error]
  faults: [DRIVE_TIMEOUT]
