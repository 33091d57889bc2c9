#!/usr/bin/env bash
# make_corpus.sh [DIR] — writes stereo_fuzz's seed corpus (default: corpus/ next to this script):
# pseudo-random inputs of several lengths from a fixed seed (the harness reads them through
# FuzzedDataProvider, so any bytes are a valid input; the lengths cover tiny images, images with
# models, and the largest pixel payloads). The seeds are committed; rerun only when the harness's
# input layout changes.
set -euo pipefail
dir=${1:-"$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/corpus"}
mkdir -p "$dir"
python3 - "$dir" <<'PY'
import random, sys, os
rng = random.Random(2006)
for n in (48, 256, 1024, 3000, 6000, 8192):
    with open(os.path.join(sys.argv[1], f"random_{n}"), "wb") as f:
        f.write(bytes(rng.getrandbits(8) for _ in range(n)))
PY
