#!/usr/bin/env bash
# Convergence of the coupled settling disk in cells per diameter: the disk of
# benchmarks/coupled/settling_disk.prm on 20 x 20 ... 320 x 320 Q2/Q1 cells
# (4, 8, 16, 32, 64 cells per diameter, the automatic penalty, flow step
# 5 ms throughout), its velocity and the distance fallen at t = 0.2 s
# against the finest mesh, against the cells per diameter and the wall time:
#   benchmarks/run_coupled_mesh_convergence.sh [BUILD_DIR=build] [OUT_DIR=benchmarks/results] [REFINEMENTS="2 3 4 5 6"]
# -> coupled_mesh_convergence.{csv,png}; about ten minutes on one core.
set -euo pipefail
build=$(realpath "${1:-build}")
out=$(realpath -m "${2:-benchmarks/results}")
refinements=${3:-"2 3 4 5 6"}
here=$(dirname "$(realpath "$0")")
mkdir -p "$out"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
csv="$work/rows.csv"
echo "cells_per_diameter,cells,velocity,height,wall_seconds" > "$csv"
for k in $refinements; do
  dir="$work/ref_$k"
  mkdir -p "$dir"
  cp "$here/coupled/settling_disk.csv" "$dir/"
  # 5 coarse cells per metre: 2^k cells per diameter (D = 0.2 m)
  sed -e "s/  set subdivisions   = 4, 4/  set subdivisions   = 5, 5/" \
      -e "s/  set refinements    = 3/  set refinements    = $k/" \
    "$here/coupled/settling_disk.prm" > "$dir/run.prm"
  start=$(date +%s%N)
  (cd "$dir" && "$build/meltdem" run.prm > log.txt)
  end=$(date +%s%N)
  last=$(tail -n 1 "$dir/out/history.csv")
  vy=$(echo "$last" | cut -d, -f6)
  y=$(echo "$last" | cut -d, -f4)
  cells=$(grep -m1 "flow mesh:" "$dir/log.txt" | sed 's/.*flow mesh: \([0-9]*\) cells.*/\1/')
  echo "$((1 << k)),$cells,$vy,$y,$(( (end - start) / 1000000 ))e-3" | tee -a "$csv"
done
/usr/bin/python3 "$here/plot_coupled_convergence.py" mesh "$csv" \
  "$out/coupled_mesh_convergence.csv" "$out/coupled_mesh_convergence.png"
cat "$out/coupled_mesh_convergence.csv"
