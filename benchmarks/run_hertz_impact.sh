#!/usr/bin/env bash
# Runs the Hertz impact benchmark and plots it:
#   benchmarks/run_hertz_impact.sh [BUILD_DIR=build] [OUT_DIR=benchmarks/results]
set -euo pipefail
build=${1:-build}
out=${2:-benchmarks/results}
mkdir -p "$out"
"$build/benchmarks/hertz_impact_convergence" 5 | tee "$out/hertz_impact_convergence.csv"
/usr/bin/python3 "$(dirname "$0")/plot_hertz_impact.py" "$out/hertz_impact_convergence.csv" "$out/hertz_impact_convergence.png"
echo "wrote $out/hertz_impact_convergence.csv and .png"
