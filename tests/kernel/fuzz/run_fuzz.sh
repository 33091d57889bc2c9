#!/usr/bin/env bash
# run_fuzz.sh [--source DIR] [--build DIR] [--cxx CLANG++] [--cc CLANG] [--seconds N]
#             [--jobs N] [--target NAME] [--corpus DIR] [--max-len N] [-- LIBFUZZER ARGS...]
# Configures a nested clang build of the project with MER_FUZZ=ON (default build/fuzz), builds
# only the fuzz target (default kernel_fuzz; also stereo_fuzz, tests/autonomy/fuzz) (-j2) and
# fuzzes for N seconds (default 60) from the committed seed corpus (default
# tests/kernel/fuzz/corpus) plus the build's own growing corpus (<build>/corpus for kernel_fuzz,
# <build>/corpus-NAME for other targets, kept between runs). Exit status: 0 clean; non-zero on a
# crash, a sanitizer report or an oracle failure (the input is saved under <build>/artifacts/
# (artifacts-NAME for other targets); replay it with `<build>/.../kernel_fuzz FILE`,
# MER_FUZZ_TRACE=1 prints every event). Prints executions per second and the total.
#
# Longer runs:
#   tests/kernel/fuzz/run_fuzz.sh --build build/default/fuzz --seconds 3600
#   tests/kernel/fuzz/run_fuzz.sh --build build/default/fuzz --seconds 3600 --jobs 2  # 2 workers
#   tests/kernel/fuzz/run_fuzz.sh --seconds 600 -- -seed=0 -use_value_profile=1   # random seed
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
src=$(cd "$here/../../.." && pwd)
bin=""
cxx=clang++-14
cc=clang-14
seconds=60
workers=1
target=kernel_fuzz
seeds=""
max_len=4096
extra=()
while [ $# -gt 0 ]; do
  case $1 in
    --source) src=$(cd "$2" && pwd); shift 2 ;;
    --build) bin=$2; shift 2 ;;
    --cxx) cxx=$2; shift 2 ;;
    --cc) cc=$2; shift 2 ;;
    --seconds) seconds=$2; shift 2 ;;
    --jobs) workers=$2; shift 2 ;;
    --target) target=$2; shift 2 ;;
    --corpus) seeds=$(cd "$2" && pwd); shift 2 ;;
    --max-len) max_len=$2; shift 2 ;;
    --) shift; extra=("$@"); break ;;
    *) echo "run_fuzz: unknown argument $1" >&2; exit 2 ;;
  esac
done
[ -n "$bin" ] || bin="$src/build/fuzz"
[ -n "$seeds" ] || seeds="$here/corpus"
suffix=""
[ "$target" = kernel_fuzz ] || suffix="-$target"
mkdir -p "$bin"
bin=$(cd "$bin" && pwd)

flags="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer"
start=$(date +%s)
if [ ! -f "$bin/build/CMakeCache.txt" ]; then
  cmake -S "$src" -B "$bin/build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DMER_FUZZ=ON \
    -DMER_BUILD_BENCH=OFF -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_C_COMPILER="$cc" \
    -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_C_FLAGS="$flags" > "$bin/configure.log" 2>&1 ||
    { cat "$bin/configure.log"; exit 1; }
fi
cmake --build "$bin/build" --target "$target" -j2 > "$bin/build$suffix.log" 2>&1 || { tail -60 "$bin/build$suffix.log"; exit 1; }
exe=$(find "$bin/build" -type f -name "$target" -perm -u+x | head -1)
[ -n "$exe" ] || { echo "run_fuzz: $target not found under $bin/build" >&2; exit 1; }
echo "run_fuzz: built $exe in $(( $(date +%s) - start )) s"

corpus="$bin/corpus$suffix"
artifacts="$bin/artifacts$suffix"
mkdir -p "$corpus" "$artifacts"
export ASAN_OPTIONS="halt_on_error=1:abort_on_error=1:detect_leaks=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
args=(-max_total_time="$seconds" -max_len="$max_len" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1
      -artifact_prefix="$artifacts/" -seed="${MER_FUZZ_SEED:-2006}")
if [ "$workers" -gt 1 ]; then args+=(-workers="$workers" -jobs="$workers"); fi
log="$bin/fuzz$suffix.log"
echo "run_fuzz: fuzzing for $seconds s: $exe ${args[*]} ${extra[*]} $corpus $seeds"
status=0
"$exe" "${args[@]}" "${extra[@]}" "$corpus" "$seeds" > "$log" 2>&1 || status=$?
execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | awk '{ s += $2 } END { print s + 0 }' || true)
rate=$(grep -o 'stat::average_exec_per_sec: *[0-9]*' "$log" | awk '{ s += $2 } END { print s + 0 }' || true)
cov=$(grep -Eo 'cov: [0-9]+ ft: [0-9]+ corp: [0-9]+' "$log" | tail -1 || true)
if [ "$status" -ne 0 ]; then
  echo "run_fuzz: FAILED (exit $status): a crash, a sanitizer report or an oracle failure"
  grep -v '^#[0-9]' "$log" | tail -80
  ls -l "$artifacts/"
  exit 1
fi
echo "run_fuzz: clean: $execs executions in $seconds s, $rate exec/s; $cov"
echo "run_fuzz: corpus $(ls "$corpus" | wc -l) entries in $corpus (log: $log)"
