#!/usr/bin/env bash
# Schaefer-Turek 2D-1: error against wall time per refinement, CSV and PNG:
#   benchmarks/run_schaefer_turek.sh [BUILD_DIR=build] [OUT_DIR=benchmarks/results] [FIRST=0] [LAST=2]
set -euo pipefail
build=${1:-build}
out=${2:-benchmarks/results}
mkdir -p "$out"
tmp=$(mktemp "$out/schaefer_turek_2d1.csv.XXXXXX")
"$build/benchmarks/schaefer_turek_2d1" "${3:-0}" "${4:-2}" | tee "$tmp"
mv "$tmp" "$out/schaefer_turek_2d1.csv"
/usr/bin/python3 "$(dirname "$0")/plot_schaefer_turek.py" "$out/schaefer_turek_2d1.csv" "$out/schaefer_turek_2d1.png"
echo "wrote $out/schaefer_turek_2d1.csv and .png"
