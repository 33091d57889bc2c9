#!/usr/bin/env bash
# cppcheck.sh CPPCHECK SOURCE_DIR BUILD_DIR — cppcheck (the F´ recipe, research notes §4.4) on
# kernel/, platform/ (its adapters included), autonomy/ (likewise), sim/ and apps/ with the
# project's include paths; suppressions, each with its reason, in
# tests/analysis/cppcheck-suppressions.txt. Checks the flight configuration only
# (-DMER_KERNEL_MUTANT=0: no seeded mutant, see tests/mutation/) on x86-64 (-D__x86_64__: the
# stereo correlator's CPU dispatch as it is built here). Fails on any finding.
set -euo pipefail
cppcheck=$1
src=$(cd "$2" && pwd)
build=$(cd "$3" && pwd)
cd "$src"
echo "cppcheck: $("$cppcheck" --version) on kernel/ platform/ autonomy/ sim/ apps/"
"$cppcheck" --enable=warning,style,performance,portability --inconclusive --inline-suppr \
  --std=c++20 --language=c++ --error-exitcode=1 --quiet \
  --suppressions-list=tests/analysis/cppcheck-suppressions.txt \
  -I kernel/include -I platform/include -I platform/src -I platform/adapters/include \
  -I autonomy/include -I autonomy/adapters/include -I sim/include -I sim/src -I "$build/generated" \
  -DMER_KERNEL_MUTANT=0 -D__x86_64__ \
  --template='{file}:{line}:{column}: {severity}:{inconclusive:inconclusive:} {message} [{id}]' \
  kernel/src platform/src platform/adapters/src autonomy/src autonomy/adapters/src sim/src apps
echo "cppcheck: no findings"
