#!/usr/bin/env bash
# `trenchtrace plan` against Monte-Carlo on every scenario (best only), on both cores.
# Usage: bash bench/plan.sh [SEEDS]   (default 200)  -> bench/results/plan.md
# BUILD_DIR selects the build folder (default: build).
exec bash "$(dirname "${BASH_SOURCE[0]}")/monte_carlo.sh" bench_plan plan "${1:-200}"
