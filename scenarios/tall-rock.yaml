# tall-rock — a 35 cm dome (taller than a wheel) under the left wheel line of a 3 m straight
# ARC, driven blind. The front wheel climbs it (a rocker-bogie can), the ground truth counts the
# wheels' contacts with a rock taller than the step limit as hazards, and when the middle wheel
# follows, the bogie folds past the kernel's 30 deg limit: SUSPENSION stops the drive (Motion
# error). tests/drive/mobility_drive_test.cpp checks the contacts.
name: tall-rock
seed: 4
profile: spirit
terrain:
  size_m: [12, 8]
  rock_list:
    - {x: 1.45, y: 0.5, diameter_m: 0.7, height_m: 0.35}
rover: {x: 0, y: 0, heading_deg: 0}
sol: {start: "11:00", tod_limit: "12:00"}
sequence:
  - {cmd: ARC, length_m: 3.0}
expect:
  outcomes: [motion_error]
  faults: [SUSPENSION]
