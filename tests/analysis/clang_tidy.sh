#!/usr/bin/env bash
# clang_tidy.sh CLANG_TIDY BUILD_DIR SOURCE_DIR [PART] — runs clang-tidy with -p BUILD_DIR (its
# compile_commands.json) on every kernel, platform (objects included), autonomy and sim source
# (sim's physics component included since issue 11), the adapters of platform and autonomy (the
# camera-model JSON reader; OpenCV images and stereo output files), apps/ and
# tests/analysis/header_check.cpp (which includes tests/kernel/support/ and
# tests/platform/support/). kernel/ is checked against kernel/.clang-tidy (the strict profile), the
# rest against the root .clang-tidy; headers are checked through the sources that include them
# (HeaderFilterRegex). Fails on any finding. MER_ANALYSIS_JOBS (default 2) files at a time.
#
# PART (default all) checks one part only, so ctest can spread the work: kernel (kernel/src and
# header_check.cpp), flight (platform/ and autonomy/, their adapters included), sim (sim/ and apps/).
set -euo pipefail
tidy=$1
build=$(cd "$2" && pwd)
src=$(cd "$3" && pwd)
jobs=${MER_ANALYSIS_JOBS:-2}
db="$build/compile_commands.json"
[ -f "$db" ] || { echo "clang_tidy: no $db (configure with CMAKE_EXPORT_COMPILE_COMMANDS=ON)" >&2; exit 1; }

cd "$src"
files=()
part=${4:-all}
case "$part" in
  kernel) globs="kernel/src/*.cpp tests/analysis/header_check.cpp" ;;
  flight) globs="platform/src/*.cpp platform/src/objects/*.cpp platform/adapters/src/*.cpp autonomy/src/*.cpp
                 autonomy/adapters/src/*.cpp" ;;
  sim) globs="sim/src/*.cpp sim/src/*/*.cpp apps/*/*.cpp" ;;
  all) globs="kernel/src/*.cpp platform/src/*.cpp platform/src/objects/*.cpp platform/adapters/src/*.cpp
              autonomy/src/*.cpp autonomy/adapters/src/*.cpp
              sim/src/*.cpp sim/src/*/*.cpp apps/*/*.cpp tests/analysis/header_check.cpp" ;;
  *) echo "clang_tidy: unknown part '$part' (kernel, flight, sim or all)" >&2; exit 2 ;;
esac
# shellcheck disable=SC2086  # the globs expand here
for f in $globs; do
  [ -f "$f" ] || continue
  if ! grep -qF "\"file\": \"$src/$f\"" "$db"; then
    echo "clang_tidy: $f is not in $db: is it part of a target?" >&2
    exit 1
  fi
  files+=("$src/$f")
done

logs=$(mktemp -d)
trap 'rm -rf "$logs"' EXIT
echo "clang_tidy: $("$tidy" --version | grep -m1 -o 'version [0-9.]*'), part $part, ${#files[@]} files, $jobs at a time, database $db"
export tidy build logs
printf '%s\n' "${files[@]}" | xargs -P "$jobs" -I{} bash -c '
  f={}; log="$logs/$(echo "${f#/}" | tr / _).log"
  if "$tidy" -p "$build" --quiet --extra-arg=-Wno-unknown-warning-option "$f" > "$log" 2>&1; then
    echo ok > "$log.rc"
  else
    echo failed > "$log.rc"
  fi'

findings=$(cat "$logs"/*.log | grep -E '^[^ ].*:[0-9]+:[0-9]+: (warning|error):' | sort -u || true)
failed=$(cat "$logs"/*.rc | grep -c failed || true)
if [ -n "$findings" ] || [ "$failed" -ne 0 ]; then
  cat "$logs"/*.log | grep -v '^[0-9]* warnings\? generated' || true
  n=$(printf '%s\n' "$findings" | grep -c . || true)
  echo
  echo "clang_tidy: $n finding(s), clang-tidy failed on $failed file(s):"
  printf '%s\n' "$findings" | sed "s|^$src/||"
  exit 1
fi
echo "clang_tidy: no findings"
