#!/usr/bin/env bash
# Powder-spreading trend: runs the flagship scene (parameter_files/powder_spreading.prm)
# at several blade speeds and gaps, everything else unchanged, and collects the layer
# metrics of each run with its wall time into one CSV and a PNG:
#   benchmarks/run_spreading_trend.sh [BUILD_DIR=build] [OUT_DIR=benchmarks/results]
# Each run takes a few minutes on one core; the variants run one after another.
# Variants (SPREADING_VARIANTS): lines "blade speed [m/s] gap [m]"; the round blade
# travels 6.6 mm after settling. Runs go to SPREADING_WORK_DIR (default OUT_DIR/spreading_runs).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=$(cd "${1:-build}" && pwd)
out=${2:-$here/results}
mkdir -p "$out"
out=$(cd "$out" && pwd)
base=$here/../parameter_files/powder_spreading.prm
variants=${SPREADING_VARIANTS:-"0.05 0.0002
0.1 0.0002
0.2 0.0002
0.1 0.00015
0.1 0.00025"}
csv=$out/spreading_trend.csv
tmp=$(mktemp "$csv.XXXXXX")
echo "blade_speed,gap,packing_fraction,mean_surface_height,surface_height_deviation,uncovered_fraction,particles_in_layer,wall_seconds" > "$tmp"
while read -r speed gap; do
  [ -z "$speed" ] && continue
  name="speed_${speed}_gap_${gap}"
  dir=${SPREADING_WORK_DIR:-$out/spreading_runs}/$name
  mkdir -p "$dir"
  # the round blade (radius 2.5 mm, lowest point at the gap) crosses 6.6 mm
  # from t = 0.02 s, then 5 ms to come to rest
  motion_end=$(python3 -c "print(0.02 + 0.0066 / $speed)")
  end_time=$(python3 -c "print(0.02 + 0.0066 / $speed + 0.005)")
  axis_height=$(python3 -c "print($gap + 0.0025)")
  sed -e "s|^\(  set end time *= \).*|\1$end_time|" \
      -e "s|^\(    set point        = -0.0019, 0, \).*|\1$axis_height|" \
      -e "s|^\(    set velocity     = \).*|\1$speed, 0, 0|" \
      -e "s|^\(    set motion end   = \).*|\1$motion_end|" \
      -e "s|^\(  set layer height = \).*|\1$gap|" \
      -e "s|^\(  set directory *= \).*|\1$dir|" "$base" > "$dir/spreading.prm"
  for key in "end time *= $end_time" "point        = -0.0019, 0, $axis_height" "velocity     = $speed" \
             "motion end   = $motion_end" "layer height = $gap"; do
    grep -q "$key" "$dir/spreading.prm" || { echo "could not set '$key' in $base" >&2; exit 1; }
  done
  start=$(date +%s.%N)
  "$build/meltdem" "$dir/spreading.prm" > "$dir/log.txt"
  seconds=$(python3 -c "print(round($(date +%s.%N) - $start, 1))")
  row=$(sed -n 2p "$dir/layer_metrics.csv" | cut -d, -f5-9)
  echo "$speed,$gap,$row,$seconds" | tee -a "$tmp"
done <<< "$variants"
mv "$tmp" "$csv"
/usr/bin/python3 "$here/plot_spreading_trend.py" "$csv" "$out/spreading_trend.png"
echo "wrote $csv and $out/spreading_trend.png"
