# malformed: `seed` given twice -> line 7
name: duplicate-key
seed: 1
terrain:
  size_m: [10, 10]
sequence: [{cmd: CAL_STEERING}]
seed: 2
