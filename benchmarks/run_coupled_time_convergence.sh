#!/usr/bin/env bash
# Order in time of the coupled scheme: the settling disk of
# benchmarks/coupled/settling_disk.prm with flow time steps 0.02 ... 0.000625 s,
# errors of the velocity and height at t = 0.2 s against the smallest step,
# against the step and the wall time:
#   benchmarks/run_coupled_time_convergence.sh [BUILD_DIR=build] [OUT_DIR=benchmarks/results]
# -> coupled_time_convergence.{csv,png}; about five minutes on one core.
set -euo pipefail
build=$(realpath "${1:-build}")
out=$(realpath -m "${2:-benchmarks/results}")
here=$(dirname "$(realpath "$0")")
mkdir -p "$out"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
csv="$work/rows.csv"
echo "flow_time_step,dem_substeps,velocity,height,wall_seconds" > "$csv"
for dt in 0.02 0.01 0.005 0.0025 0.00125 0.000625; do
  dir="$work/dt_$dt"
  mkdir -p "$dir"
  cp "$here/coupled/settling_disk.csv" "$dir/"
  sed "s/  set flow time step = 0.005/  set flow time step = $dt/" \
    "$here/coupled/settling_disk.prm" > "$dir/run.prm"
  start=$(date +%s%N)
  (cd "$dir" && "$build/meltdem" run.prm > log.txt)
  end=$(date +%s%N)
  last=$(tail -n 1 "$dir/out/history.csv")
  sub=$(tail -n 1 "$dir/out/coupling.csv" | cut -d, -f3)
  vy=$(echo "$last" | cut -d, -f6)
  y=$(echo "$last" | cut -d, -f4)
  echo "$dt,$sub,$vy,$y,$(( (end - start) / 1000000 ))e-3" >> "$csv"
done
/usr/bin/python3 "$here/plot_coupled_convergence.py" time "$csv" \
  "$out/coupled_time_convergence.csv" "$out/coupled_time_convergence.png"
cat "$out/coupled_time_convergence.csv"
