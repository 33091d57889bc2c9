#!/usr/bin/env bash
# sanitize.sh SOURCE_DIR BINARY_DIR CXX_COMPILER C_COMPILER [TARGET...] — builds the kernel's tests
# with AddressSanitizer + UndefinedBehaviorSanitizer (-DMER_SANITIZE=ON, Debug) in a nested build
# tree BINARY_DIR and runs them; any sanitizer report stops the run and fails the test.
# TARGETs (default: kernel_unit_test kernel_state_test): the first must exist; the others are
# built and run when the project defines them. Only these targets are built, -j${MER_ANALYSIS_JOBS:-2}.
set -euo pipefail
src=$(cd "$1" && pwd)
bin=$2
cxx=$3
cc=$4
shift 4
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(kernel_unit_test kernel_state_test)
jobs=${MER_ANALYSIS_JOBS:-2}

export ASAN_OPTIONS="halt_on_error=1:abort_on_error=1:detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"

start=$(date +%s)
if [ ! -f "$bin/CMakeCache.txt" ]; then
  cmake -S "$src" -B "$bin" -G Ninja -DCMAKE_BUILD_TYPE=Debug -DMER_SANITIZE=ON \
    -DMER_BUILD_BENCH=OFF -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_C_COMPILER="$cc" > "$bin.configure.log" 2>&1 ||
    { cat "$bin.configure.log"; exit 1; }
else
  cmake "$bin" > "$bin.configure.log" 2>&1 || { cat "$bin.configure.log"; exit 1; }
fi
known=$(cmake --build "$bin" --target help 2>/dev/null | sed -n 's/^\([A-Za-z0-9_.+-]*\): .*/\1/p')
build=()
for i in "${!targets[@]}"; do
  t=${targets[$i]}
  if printf '%s\n' "$known" | grep -qx "$t"; then
    build+=("$t")
  elif [ "$i" -eq 0 ]; then
    echo "sanitize: the project defines no target $t" >&2
    exit 1
  else
    echo "sanitize: no target $t in this project (skipped)"
  fi
done
echo "sanitize: building ${build[*]} in $bin (ASan + UBSan, Debug, -j$jobs)"
cmake --build "$bin" --target "${build[@]}" -j"$jobs" > "$bin.build.log" 2>&1 || { tail -50 "$bin.build.log"; exit 1; }
built=$(date +%s)
echo "sanitize: built in $((built - start)) s"

status=0
for t in "${build[@]}"; do
  exe=$(find "$bin" -type f -name "$t" -perm -u+x | head -1)
  [ -n "$exe" ] || { echo "sanitize: $t built but not found under $bin" >&2; exit 1; }
  t0=$(date +%s)
  # The same rapidcheck parameters as ctest (tests/kernel/property/CMakeLists.txt).
  if RC_PARAMS="${RC_PARAMS:-seed=2006 max_success=300}" "$exe" --gtest_brief=1 > "$bin/$t.log" 2>&1; then
    echo "sanitize: $t passed under ASan + UBSan in $(( $(date +%s) - t0 )) s ($(grep -Eo '[0-9]+ tests? from [0-9]+ test suites? ran' "$bin/$t.log" | tail -1))"
  else
    echo "sanitize: $t FAILED under ASan + UBSan:"
    tail -60 "$bin/$t.log"
    status=1
  fi
done
echo "sanitize: total $(( $(date +%s) - start )) s"
exit "$status"
