# rock-climb-20cm — a single 20 cm dome (the step limit GESTALT uses for nominal driving) under
# the left wheel line of a 3 m straight ARC. Every left wheel goes over it (the climbing wheel
# drawing about twice its flat-side twin's current) and the rover arrives; a rock no taller than
# a wheel diameter is no hazard for the ground truth.
name: rock-climb-20cm
seed: 4
profile: spirit
terrain:
  size_m: [12, 8]
  rock_list:
    - {x: 1.30, y: 0.5, diameter_m: 0.4, height_m: 0.20}
rover: {x: 0, y: 0, heading_deg: 0}
sol: {start: "11:00", tod_limit: "12:00"}
sequence:
  - {cmd: ARC, length_m: 3.0}
expect:
  outcomes: [success]
  faults: []
  hazard_contacts_max: 0
