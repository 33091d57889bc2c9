# tod-limit — the time-of-day limit (Table 1: TOD, a goal error).
#
# The sol's drive window closes one minute after it opens, but the 3 m arc needs about 80 s of
# driving: the limit is reached during the command.
name: tod-limit
seed: 5
profile: spirit
terrain:
  size_m: [12, 8]
rover: {x: 0, y: 0, heading_deg: 0}
sol: {start: "11:00", tod_limit: "11:01"}   # "HH:MM" or "HH:MM:SS", local solar time
sequence:
  - {cmd: ARC, length_m: 3.0}
expect:
  outcomes: [goal_error]
  faults: [TOD]
