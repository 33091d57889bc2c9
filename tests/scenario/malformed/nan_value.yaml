# malformed: a NaN heading -> line 5
name: nan-value
terrain:
  size_m: [10, 10]
rover: {x: 0, y: 0, heading_deg: .nan}
sequence:
  - {cmd: CAL_STEERING}
