#!/bin/sh
# check_expect.sh — runs `rover check` and asserts its exit code and a phrase of its output.
#   check_expect.sh ROVER EXPECTED_EXIT PHRASE [ARGS...]
# PHRASE is matched as a fixed string against stderr (exit != 0) or stdout (exit 0).
# ARGS "@binary:FILE" makes FILE a binary scenario (a NUL byte on line 2) and checks it.
rover=$1; want=$2; phrase=$3; shift 3
args=""
for a in "$@"; do
  case $a in
    @binary:*) f=${a#@binary:}; printf 'name: bin\nseed: \000\001\n' > "$f"; a=$f ;;
  esac
  args="$args $a"
done
# shellcheck disable=SC2086
"$rover" check $args > check.out 2> check.err
got=$?
if [ "$got" -ne "$want" ]; then
  echo "exit code $got, expected $want"; cat check.out check.err; exit 1
fi
if [ "$want" -eq 0 ]; then out=check.out; else out=check.err; fi
if ! grep -qF -- "$phrase" "$out"; then
  echo "output does not contain: $phrase"; cat check.out check.err; exit 1
fi
if [ "$want" -ne 0 ] && [ "$(wc -l < check.err)" -ne 1 ]; then
  echo "error is not one line:"; cat check.err; exit 1
fi
exit 0
