# tilt-slope — the reactive tilt check (Table 1: TILT, a motion error).
#
# The rover starts on level ground and drives straight at the flank of a hill whose steepest
# slope (h*pi/(2R) = 1.0*pi/10 = 0.314, i.e. 17.4 deg, at 2.5 m from its centre) is well above
# the tilt limit, lowered here from 30 deg to 8 deg. The slope passes 8 deg about 1.7 m into
# the drive; the 4 m arc would reach 3.5 m up the flank. TILT stops the drive and latches.
name: tilt-slope
seed: 3
profile: spirit
params:
  tilt_limit_deg: 8          # kernel limit (registry range 0..45 deg)
terrain:
  size_m: [16, 12]
  hills:
    - {x: 6, y: 0, radius_m: 5, height_m: 1.0}   # cosine bump: foot at x = 1, top at x = 6
rover: {x: 0, y: 0, heading_deg: 0}
sol: {start: "11:00", tod_limit: "12:00"}
sequence:
  - {cmd: ARC, length_m: 4.0}
expect:
  outcomes: [motion_error]
  faults: [TILT]
