#!/usr/bin/env bash
# build.sh [PRESET] — installs missing packages (bootstrap.sh), configures the CMake preset once
# (default: "default", binary dir build/PRESET) and builds it. Presets: CMakePresets.json.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

preset=${1:-default}
scripts/bootstrap.sh
if [ ! -f "build/$preset/CMakeCache.txt" ]; then
  cmake --preset "$preset"
fi
cmake --build --preset "$preset" -j"$(nproc)"
