#!/usr/bin/env bash
# Runs the obstacle-exchange benchmark on 1 and 2 ranks and plots it:
#   benchmarks/run_obstacle_exchange.sh [BUILD_DIR=build] [OUT_DIR=benchmarks/results] [REPEATS=5]
# About five minutes.
set -euo pipefail
build=${1:-build}
out=${2:-benchmarks/results}
repeats=${3:-5}
mkdir -p "$out"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
tmp=$(mktemp "$out/obstacle_exchange.csv.XXXXXX")
"$build/benchmarks/obstacle_exchange" "$repeats" > "$tmp"
mpirun -np 2 "$build/benchmarks/obstacle_exchange" "$repeats" | tail -n +2 >> "$tmp"
mv "$tmp" "$out/obstacle_exchange.csv"
cat "$out/obstacle_exchange.csv"
/usr/bin/python3 "$(dirname "$0")/plot_obstacle_exchange.py" "$out/obstacle_exchange.csv" "$out/obstacle_exchange.png"
echo "wrote $out/obstacle_exchange.csv and .png"
