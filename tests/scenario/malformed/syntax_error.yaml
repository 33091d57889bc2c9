# malformed: an unclosed flow mapping -> YAML syntax error on line 7 (yaml-cpp's: where it fails)
name: syntax-error
terrain:
  size_m: [10, 10]
sequence:
  - {cmd: ARC, length_m: 1
faults: []
