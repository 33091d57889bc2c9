#!/usr/bin/env bash
# make_corpus.sh [DIR] — writes the fuzzer's seed corpus (default: corpus/ next to this script).
# The seeds are committed; rerun this only when the input format of kernel_fuzz.cpp changes.
# Each seed is a short, readable event sequence in that format; byte by byte:
#   first byte 01         start from the "ready" preamble (resources granted, tables ok, pose)
#   op byte               (clock << 3) | kind; kind 0 command, 1 proposal, 2 sample, 3 resource,
#                         4 report, 5 tick, 6 nominal sample, 7 clock only; clock 1..24 = ×125 ms
#   command               op, header (bit0 timeout, bit1 tod limit, bit2 raw tod), [duration],
#                         [tod], body (0 ARC, 1 TURN, 2 STEER, 3 CAL, 4 GOTO, 5 ROCK, 6 STOP,
#                         7 CLEAR, 8 KEEPOUT add, 9 KEEPOUT clear, 10 SET_PARAMS), its numbers
#   numbers               one selector byte: 00 0.0, 02 1.0, 04 0.5, 0b 2.0, 0d 5.0, 0f 20.0,
#                         1f 60°, 1d 30°, 35 +inf, 36 -inf, 37 NaN, ff + 8 raw bytes (see kNumbers)
set -euo pipefail
dir=${1:-"$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/corpus"}
mkdir -p "$dir"
seed() { printf "$2" > "$dir/$1"; }

# A directed 1 m arc: admitted, 8 Hz samples, DRIVE reports the primitive done -> success.
seed directed_arc      '\x01\x08\x00\x00\x00\x02\x00\x0e\x0e\x0e\x0c\x00'
# GO_TO_WAYPOINT (20, 0) tol 1 in autonav; a 0.5 m arc proposed on a good map around the
# rover; done; goal reached.
seed autonav_goto      '\x01\x08\x00\x04\x0f\x00\x02\x06\x09\x00\x00\x04\x00\xc8\x00\x0e\x0c\x00\x0c\x01'
# An arc, then a 60° roll: TILT latches; an arc is refused (motion_latched); CLEAR; arc again.
seed tilt_latch        '\x01\x08\x00\x00\x00\x02\x00\x0a\x01\x00\x1f\x08\x00\x00\x00\x02\x00\x08\x00\x07\x08\x00\x00\x00\x02\x00'
# NaN / inf in every command that carries numbers, and in a proposal's primitive and map.
seed nonfinite         '\x01\x08\x00\x00\x37\x02\x00\x08\x00\x01\x35\x08\x00\x02\x00\x36\x08\x00\x04\x37\x00\x02\x06\x08\x00\x04\x0f\x00\x02\x06\x09\x00\x37\x04\x02\x37\x00\x0b\x08\x04\x00\x00\x09\x00\x00\x04\x02\x37\x00\x0b\x08\x04\x00\x00\x08\x00\x08\x37\x00\x04'
# A goal command, a second command while it runs (BUSY), STOP_DRIVING, CLEAR_MOTION_ERROR.
seed busy_stop         '\x01\x08\x00\x04\x0f\x00\x02\x06\x08\x00\x00\x00\x02\x00\x08\x00\x06\x08\x00\x07'
# A 1 s command timeout on a 20 m arc, then ticks 3 s apart (WAYPT_TIMEOUT); a TOD-limited
# command whose window closes after 2 s.
seed timeouts          '\x01\x08\x01\x08\x00\x00\x0f\x00\xc5\xc5\x08\x02\x10\x00\x00\x0f\x00\xc5\xc5'
# A keep-out 2 m ahead; an arc into it is refused (keepout); SET_PARAMS (tilt limit at its
# maximum, image step at its default); KEEPOUT clear; the arc is admitted.
seed keepout_params    '\x01\x08\x00\x08\x0b\x00\x04\x08\x00\x00\x00\x02\x00\x08\x00\x0a\x02\x00\x02\x0a\x03\x08\x00\x09\x08\x00\x00\x00\x02\x00'
# The mission clock set just below its 2^32 ms wrap; an arc runs across the wrap.
seed clock_wrap        '\x01\xff\x00\xff\xff\xff\x00\x00\x00\x00\x08\x00\x00\x00\x02\x00\xc5\xc5\xc5\x0e\x0c\x00'
# A guarded 3 m arc: the first step is proposed on a map of goodness 10 -> NO_PATH.
seed guarded_no_path   '\x01\x08\x00\x00\x00\x0c\x04\x09\x00\x00\x02\x00\x0a\x00'
# Reports and resources while moving: a Visodom failure, bad tables (BAD_TABLES latches),
# tables ok, CLEAR; IDD unstowed (IDD latches), stowed, CLEAR; ACM not OK (ACM); NO_PROGRESS.
seed resources_reports '\x01\x08\x00\x00\x00\x0f\x00\x0c\x04\x0c\x08\x0c\x09\x08\x00\x07\x08\x00\x00\x00\x0f\x00\x0b\x03\x0b\x07\x08\x00\x07\x08\x00\x00\x00\x0f\x00\x0b\x01\x0b\x05\x08\x00\x00\x00\x0f\x00\x0c\x03'
# A raw-double proposal in a visodom arc (8 raw bytes: the double 0.75), visodom failures.
seed raw_doubles       '\x01\x08\x00\x00\x00\x02\x01\x09\x00\x00\xff\x00\x00\x00\x00\x00\x00\xe8\x3f\x01\x0c\x04\x0c\x04\x0c\x00'
# Regression: the rover at (1, 1), an autonav goal, a turn proposed on a map whose origin is the
# rover and whose cell is the smallest denormal (found by the fuzzer): 1/cell overflows to inf and
# the cell-index arithmetic of check_goodness made a NaN, then an out-of-range cell index.
seed regress_denormal_cell '\x01\x0a\x40\x02\x02\x00\x08\x00\x04\x0f\x00\x02\x06\x09\x01\x04\x02\x02\x02\x2a\x05\x05\xc8\x00'
echo "wrote $(ls "$dir" | wc -l) seeds to $dir"
