# image_corrupt — IMG returns a corrupted frame (bad header or checksum) when visodom grabs its
# images (Table 1: IMG, "IMG reported an error grabbing images", a motion error). An imaging mode
# is needed: ARC in mode visodom.
name: fault-image-corrupt
seed: 11
profile: spirit
terrain:
  size_m: [12, 8]            # flat, rock-free: x in [-5, 7], y in [-4, 4]
rover: {x: 0, y: 0, heading_deg: 0}
sol: {start: "11:00", tod_limit: "12:00"}
sequence:
  - {cmd: ARC, length_m: 2.0, mode: visodom}
faults:
  - {at_step: 1, kind: image_corrupt, target: navcam}
expect:
  outcomes: [motion_error]
  faults: [IMG]
