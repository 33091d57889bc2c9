# default — the built-in scenario: what `rover drive` runs when given no SCENARIO. This file is
# embedded in the `rover` binary at build time (sim/CMakeLists.txt), so the binary runs it from any
# directory; `rover drive scenarios/default.yaml` runs the same sol (only report.json's
# `scenario_file` differs: "<built-in default>" for the embedded copy).
#
# SPEC.md: an autonomous 100 m drive across Viking-Lander-1-like terrain. Autonav (Table 2 row 7)
# with Spirit's front HAZCAMs: every step imaged, stereo, GESTALT, obstacle and waypoint votes,
# the kernel's predictive gate. What it measured (README; autonomy/README "Measured"): with the
# simulated 256x256 HAZCAM pair reliable only to about 2 m, the rover boxes itself in and ends
# with an honest NO_PROGRESS or NO_PATH after a few metres (seed 7: 1.6 m), with no hazard
# contact; the blind drive of the same terrain (mode: blind_goto) hits rocks. With no `expect:` block it
# is not one of the scenario tests (tests/drive).
name: vl1-autonav-100m
seed: 7                       # terrain and noise; --seed overrides
profile: spirit
params: {}
terrain:
  size_m: [130, 40]           # starts 5 m behind the rover, centred on it in y
  rocks: {model: golombek-rapp, k: 0.07}   # VL1-like rock abundance (Golombek & Rapp)
rover: {x: 0, y: 0, heading_deg: 0}
sol: {start: "11:00", tod_limit: "15:30"}
sequence:
  - {cmd: GO_TO_WAYPOINT, x: 100, y: 0, tolerance_m: 1.0, mode: autonav, timeout_s: 20000}
faults: []
