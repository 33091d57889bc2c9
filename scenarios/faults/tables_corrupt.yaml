# tables_corrupt — the drive look-up tables fail their checksum while drive_tables_enabled is 1
# (Table 1: BAD_TABLES, a motion error). Corrupted before the first command: the command is
# blocked at start and fails with that fault (kernel/README.md "Decisions").
name: fault-tables-corrupt
seed: 11
profile: spirit
terrain:
  size_m: [12, 8]            # flat, rock-free: x in [-5, 7], y in [-4, 4]
rover: {x: 0, y: 0, heading_deg: 0}
sol: {start: "11:00", tod_limit: "12:00"}
sequence:
  - {cmd: ARC, length_m: 2.0}                 # about 53 s at 3.75 cm/s
faults:
  - {at_s: 0, kind: tables_corrupt}
expect:
  outcomes: [motion_error]
  faults: [BAD_TABLES]
  final_within_m: {x: 0.0, y: 0.0, radius_m: 0.1}   # blocked at start: never moved
