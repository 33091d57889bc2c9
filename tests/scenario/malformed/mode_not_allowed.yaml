# malformed: ARC does not take a path-selection mode -> line 8
name: mode-not-allowed
terrain:
  size_m: [10, 10]
sequence:
  - cmd: ARC
    length_m: 1
    mode: autonav
