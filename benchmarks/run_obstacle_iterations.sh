#!/usr/bin/env bash
# The flow's FGMRES iterations per BDF step with 0 ... 1e4 moving spheres in
# a vortex, against the obstacle-free flow, at the automatic penalty and at
# a soft fixed one, and plots them:
#   benchmarks/run_obstacle_iterations.sh [BUILD_DIR=build] [OUT_DIR=benchmarks/results] [MAX_OBSTACLES=10000]
# About ten minutes on one core.
set -euo pipefail
build=${1:-build}
out=${2:-benchmarks/results}
max=${3:-10000}
mkdir -p "$out"
tmp=$(mktemp "$out/obstacle_iterations.csv.XXXXXX")
"$build/benchmarks/obstacle_iterations" "$max" 0 > "$tmp"
"$build/benchmarks/obstacle_iterations" "$max" 1e-4 | tail -n +2 >> "$tmp"
mv "$tmp" "$out/obstacle_iterations.csv"
cat "$out/obstacle_iterations.csv"
/usr/bin/python3 "$(dirname "$0")/plot_obstacle_iterations.py" "$out/obstacle_iterations.csv" "$out/obstacle_iterations.png"
echo "wrote $out/obstacle_iterations.csv and .png"
