#!/usr/bin/env bash
# The accuracy benchmark: every scenario x every method, Monte-Carlo over seeds, on both cores.
# Usage: bash bench/accuracy.sh [SEEDS]   (default 200)  -> bench/results/accuracy.md
# BUILD_DIR selects the build folder (default: build).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
seeds="${1:-200}"
build="${BUILD_DIR:-build}"
shared="$(cd .. && pwd)/shared"
export PROJ_DATA="$shared/data/proj:/usr/share/proj"
export TRENCHTRACE_WMM_COF="$shared/data/wmm/WMM2025.COF"
cmake --build "$build" --target bench_accuracy >/dev/null
"./$build/bench/bench_accuracy" --seeds "$seeds" --threads 2 --out bench/results/accuracy.md \
  --command "bash bench/accuracy.sh $seeds"
