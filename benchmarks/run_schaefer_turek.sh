#!/usr/bin/env bash
# Schaefer-Turek 2D-1: error against wall time per degree, refinement and
# method (steady Newton, BDF2 to t = 8 s), CSV and PNG:
#   benchmarks/run_schaefer_turek.sh [BUILD_DIR=build] [OUT_DIR=benchmarks/results] [FIRST=0] [LAST=2] [DEGREES="2 3"]
set -euo pipefail
build=${1:-build}
out=${2:-benchmarks/results}
degrees=${5:-2 3}
mkdir -p "$out"
tmp=$(mktemp "$out/schaefer_turek_2d1.csv.XXXXXX")
header=1
for k in $degrees; do
  if [ $header = 1 ]; then
    "$build/benchmarks/schaefer_turek_2d1" "${3:-0}" "${4:-2}" "$k" | tee "$tmp"
    header=0
  else
    "$build/benchmarks/schaefer_turek_2d1" "${3:-0}" "${4:-2}" "$k" | tail -n +2 | tee -a "$tmp"
  fi
done
mv "$tmp" "$out/schaefer_turek_2d1.csv"
/usr/bin/python3 "$(dirname "$0")/plot_schaefer_turek.py" "$out/schaefer_turek_2d1.csv" "$out/schaefer_turek_2d1.png"
echo "wrote $out/schaefer_turek_2d1.csv and .png"
