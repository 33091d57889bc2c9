#!/usr/bin/env bash
# run_mutants.sh — the seeded-mutant check (ctest label `mutation`).
#
#   run_mutants.sh SOURCE_DIR BUILD_DIR [CXX]
#
# Configures BUILD_DIR with -DMER_MUTATION_BUILD=ON: the kernel is a shared library and every
# mutant of mutants.txt a drop-in copy of it in BUILD_DIR/mutants/<k>/. Each check is built once
# and run against the real kernel (all must pass: the baseline), then against every mutant by
# LD_LIBRARY_PATH. Guard mutants (guards.hpp is header templates, which a check compiled once
# inlines unmutated) also get the guard unit tests compiled with the mutant (part of `unit`) and
# the Z3 proofs compiled with it (`z3`). Prints which checks killed each mutant and
# `mutants killed: K/N`; exits 1 unless K = N and the baseline passes.
#
# Environment:
#   MER_MUTATION_FULL=1   every check on every mutant (the kill matrix of README.md); by default
#                         (CI) a mutant's checks stop at the first that kills it, cheapest first
#   MER_MUTANTS="15 16"   only these mutants (the baseline still runs every check)
set -uo pipefail

src=${1:?usage: run_mutants.sh SOURCE_DIR BUILD_DIR [CXX]}
bld=${2:?usage: run_mutants.sh SOURCE_DIR BUILD_DIR [CXX]}
cxx=${3:-c++}
catalogue="$src/tests/mutation/mutants.txt"
jobs=$(nproc 2>/dev/null || echo 2)
start=$(date +%s)

mutants=$(sed -n 's/^\([0-9][0-9]*\) |.*/\1/p' "$catalogue" | tr '\n' ' ')
if [ -n "${MER_MUTANTS:-}" ]; then mutants=$MER_MUTANTS; fi
guard_mutants=$(sed -n 's/^\([0-9][0-9]*\) |.*| guards\.hpp.*/\1/p' "$catalogue" | tr '\n' ' ')
n=$(echo "$mutants" | wc -w)

echo "== mutation: configuring $bld"
cmake -S "$src" -B "$bld" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER="$cxx" \
  -DMER_MUTATION_BUILD=ON -DCMAKE_SKIP_BUILD_RPATH=ON -DMER_BUILD_BENCH=OFF \
  -DCMAKE_GTEST_DISCOVER_TESTS_DISCOVERY_MODE=PRE_TEST >"$bld.configure.log" 2>&1 ||
  { cat "$bld.configure.log"; echo "mutation: configure failed"; exit 1; }
targets="mer_kernel kernel_unit_test kernel_state_test kernel_exhaustive_test kernel_fcl_test kernel_to_promela"
for k in $mutants; do targets="$targets mer_kernel_m$k"; done
for k in $guard_mutants; do targets="$targets guard_proofs_m$k kernel_guards_test_m$k"; done
echo "== mutation: building the checks once and $n mutant kernels"
# shellcheck disable=SC2086
cmake --build "$bld" --target $targets -j"$jobs" >"$bld.build.log" 2>&1 ||
  { tail -50 "$bld.build.log"; echo "mutation: build failed"; exit 1; }

spin=$(command -v spin || true)
cc=$(command -v gcc || command -v cc)
run_spin="$src/proofs/spin/run_spin.sh"
ltl_names=$(sed -n 's/^[ \t]*ltl[ \t][ \t]*\([A-Za-z_][A-Za-z0-9_]*\).*/\1/p' "$src/specs/kernel.ltl")

# check NAME LIBDIR WORKDIR — runs one check against the kernel in LIBDIR; 0 = passed.
check() {
  local name=$1 lib=$2 work=$3
  mkdir -p "$work"
  case "$name" in
    unit) LD_LIBRARY_PATH="$lib" timeout 300 "$bld/tests/kernel/kernel_unit_test" --gtest_brief=1 ;;
    unit:*)  # unit:<k> — the step-level unit tests, then the guard tests compiled with mutant k
      LD_LIBRARY_PATH="$lib" timeout 300 "$bld/tests/kernel/kernel_unit_test" --gtest_brief=1 &&
        timeout 300 "$bld/tests/kernel/kernel_guards_test_m${name#unit:}" --gtest_brief=1 ;;
    property) LD_LIBRARY_PATH="$lib" RC_PARAMS="seed=2006 max_success=300" timeout 300 \
                "$bld/tests/kernel/property/kernel_state_test" --gtest_brief=1 ;;
    exhaustive) LD_LIBRARY_PATH="$lib" timeout 300 \
                  "$bld/tests/kernel/exhaustive/kernel_exhaustive_test" --gtest_brief=1 ;;
    fcl) LD_LIBRARY_PATH="$lib" timeout 300 "$bld/tests/kernel/fcl/kernel_fcl_test" --gtest_brief=1 ;;
    spin)
      [ -n "$spin" ] || { echo "spin not installed"; return 1; }
      LD_LIBRARY_PATH="$lib" timeout 300 "$bld/proofs/spin/kernel_to_promela" \
        --env "$src/proofs/spin/env.pml" --ltl "$src/specs/kernel.ltl" \
        --out "$work/kernel.pml" --tables "$work/kernel_tables.h" --states "$work/states.txt" ||
        return 1
      SPIN="$spin" CC="$cc" sh "$run_spin" build safety "$work/kernel.pml" "$work/safety" || return 1
      SPIN="$spin" CC="$cc" timeout 300 sh "$run_spin" safety "$work/safety" || return 1
      SPIN="$spin" CC="$cc" sh "$run_spin" build ltl "$work/kernel.pml" "$work/ltl" || return 1
      for p in $ltl_names; do
        SPIN="$spin" CC="$cc" timeout 300 sh "$run_spin" ltl "$p" "$work/ltl" || return 1
      done ;;
    z3:*)  # z3:<k> — the proofs of the mutated guard, compiled with mutant k's guards.hpp
      local k=${name#z3:} guard
      guard=$(sed -n "s/^$k |.*| guards\.hpp \([a-z_]*\).*/\1/p" "$catalogue")
      LD_LIBRARY_PATH="$lib" timeout 600 "$bld/proofs/z3/guard_proofs_m$k" --timeout-ms 30000 \
        --only "$guard" ;;
  esac
}

# Check order: cheapest first. MER_MUTATION_FULL=1 runs every check on every mutant (for the
# per-layer figures); by default a mutant's checks stop at the first one that kills it.
checks="unit property exhaustive fcl spin"
full=${MER_MUTATION_FULL:-0}
echo "== mutation: baseline (the real kernel) must pass every check"
for c in $checks; do
  if ! check "$c" "$bld/kernel" "$bld/runs/baseline/$c" >"$bld/baseline.$c.log" 2>&1; then
    tail -30 "$bld/baseline.$c.log"
    echo "mutation: baseline check '$c' fails on the real kernel — the mutation result would mean nothing"
    exit 1
  fi
  echo "   baseline $c: pass"
done

# Mutants run $jobs at a time (the test is RUN_SERIAL: it has the machine); each writes its
# killers to a result file, printed in catalogue order once all are done.
run_mutant() {
  local k=$1 lib="$bld/mutants/$1" mine=$checks killers="" c
  if echo " $guard_mutants " | grep -q " $k "; then
    mine="unit:$k property exhaustive z3:$k fcl spin"
  fi
  for c in $mine; do
    # Fast mode (the default, as in CI): stop at the first check that kills the mutant.
    [ -z "$killers" ] || [ "$full" = 1 ] || break
    if ! check "$c" "$lib" "$bld/runs/m$k/${c%%:*}" >"$bld/m$k.${c%%:*}.log" 2>&1; then
      killers="$killers ${c%%:*}"
    fi
  done
  echo "$killers" >"$bld/result.m$k"
}
for k in $mutants; do
  [ -f "$bld/mutants/$k/libmer_kernel.so" ] || { echo "mutation: no $bld/mutants/$k/libmer_kernel.so"; exit 1; }
  rm -f "$bld/result.m$k"
done
for k in $mutants; do
  while [ "$(jobs -rp | wc -l)" -ge "$jobs" ]; do wait -n; done
  run_mutant "$k" &
done
wait

killed=0
declare -A by_check=()
printf '%-4s %-22s %s\n' "#" "mutant" "killed by"
for k in $mutants; do
  kind=$(sed -n "s/^$k | \([^:]*\):.*/\1/p" "$catalogue")
  killers=$(cat "$bld/result.m$k" 2>/dev/null || echo "")
  for c in $killers; do by_check[$c]=$(( ${by_check[$c]:-0} + 1 )); done
  if [ -n "$killers" ]; then killed=$((killed + 1)); else killers=" SURVIVED (logs: $bld/m$k.*.log)"; fi
  printf '%-4s %-22s%s\n' "$k" "$kind" "$killers"
done
summary="by check:"
for c in unit exhaustive property fcl spin z3; do summary="$summary $c=${by_check[$c]:-0}"; done
echo "$summary"
echo "time: $(( $(date +%s) - start )) s"
echo "mutants killed: $killed/$n"
[ "$killed" -eq "$n" ]
