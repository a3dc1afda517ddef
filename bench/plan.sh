#!/usr/bin/env bash
# `trenchtrace plan` against Monte-Carlo on every scenario (best only), on both cores.
# Usage: bash bench/plan.sh [SEEDS]   (default 200)  -> bench/results/plan.md
# BUILD_DIR selects the build folder (default: build).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
seeds="${1:-200}"
build="${BUILD_DIR:-build}"
shared="$(cd .. && pwd)/shared"
export PROJ_DATA="$shared/data/proj:/usr/share/proj"
export TRENCHTRACE_WMM_COF="$shared/data/wmm/WMM2025.COF"
cmake --build "$build" --target bench_plan >/dev/null
"./$build/bench/bench_plan" --seeds "$seeds" --threads 2 --out bench/results/plan.md \
  --command "bash bench/plan.sh $seeds"
