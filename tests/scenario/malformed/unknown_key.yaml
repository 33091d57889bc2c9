# malformed: `radius` is not a key of ARC (it is radius_m) -> line 7
name: unknown-key
terrain:
  size_m: [10, 10]
sequence:
  - {cmd: ARC, length_m: 1}
  - {cmd: ARC, length_m: 1, radius: 2}
