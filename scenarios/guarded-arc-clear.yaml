# guarded-arc-clear — the same guarded 3 m ARC on flat, rock-free ground: every step is imaged
# and assessed, the kernel admits it, the arc completes.
name: guarded-arc-clear
seed: 3
profile: spirit
terrain:
  size_m: [12, 8]
rover: {x: 0, y: 0, heading_deg: 0}
sol: {start: "11:00", tod_limit: "12:00"}
sequence:
  - {cmd: ARC, length_m: 3.0, mode: guarded}
expect:
  outcomes: [success]
  faults: []
  final_within_m: {x: 3, y: 0, radius_m: 0.15}
  hazard_contacts_max: 0
