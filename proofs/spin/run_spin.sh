#!/bin/sh
# run_spin.sh — SPIN over the generated kernel model, one step of a ctest run (label `proof`).
#
#   run_spin.sh build  safety|ltl MODEL.pml WORKDIR   spin -a (+ -DLTL_ONLY for ltl), gcc pan.c
#   run_spin.sh safety             WORKDIR            ./pan: per-step assertions, invalid end states
#   run_spin.sh ltl    NAME        WORKDIR            ./pan -a -N NAME: one property of kernel.ltl
#
# MODEL.pml's kernel_tables.h must sit beside it (kernel_to_promela writes both). Each run prints
# one summary line — states stored, transitions, depth, time, errors — plus pan's full report,
# and exits 1 on any error: an assertion or claim violated, an acceptance cycle, an invalid end
# state, a search cut short by the depth bound, or a tool failure.
#
# Sizes: the model has ~10^5 reachable states (proofs/spin/README.md), so the depth bound -m and
# the hash table -w below leave a wide margin while keeping each run to a few seconds.
set -eu

SPIN=${SPIN:-spin}
CC=${CC:-gcc}
DEPTH=${SPIN_DEPTH:-2000000}   # -m: DFS depth bound (a cut-off search fails the test)
HASH=${SPIN_HASH:-23}          # -w: 2^23 hash slots

fail() { echo "run_spin.sh: $*" >&2; exit 1; }

summarise() {  # $1 label, $2 pan output file, $3 pan exit status
  out=$2
  states=$(sed -n 's/^ *\([0-9e+.]*\) states, stored.*/\1/p' "$out" | head -n 1)
  trans=$(sed -n 's/^ *\([0-9e+.]*\) transitions (= stored+matched).*/\1/p' "$out" | head -n 1)
  depth=$(sed -n 's/.*depth reached \([0-9]*\),.*/\1/p' "$out" | head -n 1)
  errors=$(sed -n 's/.*errors: \([0-9]*\).*/\1/p' "$out" | head -n 1)
  secs=$(sed -n 's/^pan: elapsed time \([0-9.e+-]*\) seconds.*/\1/p' "$out" | head -n 1)
  echo "spin $1: states stored ${states:-?}, transitions ${trans:-?}, depth ${depth:-?}," \
       "time ${secs:-?} s, errors ${errors:-?}"
  [ "$3" -eq 0 ] || fail "$1: pan exited with status $3"
  [ "${errors:-x}" = "0" ] || fail "$1: pan reports errors: ${errors:-none parsed}"
  if grep -q -e 'max search depth too small' -e 'Search not completed' -e 'assertion violated' \
             -e 'acceptance cycle' -e 'invalid end state (' -e 'out of memory' "$out"; then
    fail "$1: incomplete or failed search (see above; replay with: ./pan -r)"
  fi
}

cmd=${1:-}
case "$cmd" in
  build)
    [ $# -eq 4 ] || fail "usage: run_spin.sh build safety|ltl MODEL.pml WORKDIR"
    kind=$2; model=$3; work=$4
    [ -f "$model" ] || fail "no model $model"
    tables_dir=$(cd "$(dirname "$model")" && pwd)
    rm -rf "$work"
    mkdir -p "$work"
    cp "$model" "$work/kernel.pml"
    cd "$work"
    case "$kind" in
      safety) "$SPIN" -a kernel.pml >spin.log 2>&1 || { cat spin.log; fail "spin -a failed"; }
              # NOCLAIM: the ltl blocks are the ltl runs' job; SAFETY: asserts + end states.
              "$CC" -O2 -DSAFETY -DNOCLAIM -DNOREDUCE -I"$tables_dir" -o pan pan.c ;;
      ltl)    "$SPIN" -DLTL_ONLY -a kernel.pml >spin.log 2>&1 ||
                { cat spin.log; fail "spin -a failed"; }
              "$CC" -O2 -DNOREDUCE -I"$tables_dir" -o pan pan.c ;;
      *) fail "build: safety or ltl, not $kind" ;;
    esac
    echo "run_spin.sh: built $work/pan ($kind)"
    ;;
  safety)
    [ $# -eq 2 ] || fail "usage: run_spin.sh safety WORKDIR"
    work=$2
    [ -x "$work/pan" ] || fail "no $work/pan (run the build step first)"
    cd "$work"
    status=0
    ./pan -m"$DEPTH" -w"$HASH" >pan.out 2>&1 || status=$?
    cat pan.out
    summarise safety pan.out "$status"
    ;;
  ltl)
    [ $# -eq 3 ] || fail "usage: run_spin.sh ltl NAME WORKDIR"
    name=$2; work=$3
    [ -x "$work/pan" ] || fail "no $work/pan (run the build step first)"
    mkdir -p "$work/$name"
    cd "$work/$name"
    cp ../kernel.pml .  # pan -r replays a trail against the model in its working directory
    status=0
    ../pan -a -N "$name" -m"$DEPTH" -w"$HASH" >pan.out 2>&1 || status=$?
    cat pan.out
    grep -q "ltl formula $name" pan.out || fail "ltl $name: no such property in the model"
    summarise "ltl $name" pan.out "$status"
    ;;
  *)
    fail "usage: run_spin.sh build|safety|ltl ..."
    ;;
esac
