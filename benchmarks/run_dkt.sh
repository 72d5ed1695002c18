#!/usr/bin/env bash
# Drafting, kissing and tumbling of two disks (parameter_files/
# coupled_dkt_2d.prm) against the curves of Uhlmann (2005) and Koblitz et al.
# (2017): peak velocities, their times and the kissing time over cells per
# diameter, refinement zone and flow time step, CSV and PNG:
#   benchmarks/run_dkt.sh [BUILD_DIR=build] [OUT_DIR=benchmarks/results]
#                         [CONFIGS="16:4:0.0004"]
# CONFIGS: "cells_per_diameter:zone_radii:flow_time_step[:repulsion_range
# [:repulsion_strength]] ..." (the last two default to the scene's). One rank
# each; the runs are kept in OUT_DIR/dkt_runs/<config>/.
set -euo pipefail
build=$(realpath "${1:-build}")
out=$(realpath -m "${2:-benchmarks/results}")
configs=${3:-"16:4:0.0004"}
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$out/dkt_runs"
for cfg in $configs; do
  IFS=: read -r cpd zone dt range strength <<< "$cfg"
  scene="$here/../parameter_files/coupled_dkt_2d.prm"
  range=${range:-$(sed -n 's/^  set repulsion range *= *//p' "$scene")}
  strength=${strength:-$(sed -n 's/^  set repulsion strength *= *//p' "$scene")}
  run="$out/dkt_runs/${cpd}_${zone}_${dt}_${range}_${strength}"
  mkdir -p "$run"
  cp "$here/../parameter_files/coupled_dkt_2d.csv" "$run/"
  sed -e "s/^  set cells per diameter = .*/  set cells per diameter = $cpd/" \
      -e "s/^  set refinement zone    = .*/  set refinement zone    = $zone/" \
      -e "s/^  set flow time step     = .*/  set flow time step     = $dt/" \
      -e "s/^  set repulsion range    = .*/  set repulsion range    = $range/" \
      -e "s/^  set repulsion strength = .*/  set repulsion strength = $strength/" \
      -e "s/^  set history interval     = .*/  set history interval     = $dt/" \
      -e "s|^  set directory .*|  set directory            = $run/out|" \
      "$scene" > "$run/run.prm"
  start=$(date +%s.%N)
  "$build/meltdem" "$run/run.prm" > "$run/log"
  stop=$(date +%s.%N)
  echo "$cpd,$zone,$dt,$(echo "$stop - $start" | bc),$range,$strength" > "$run/run.txt"
  echo "cpd $cpd zone $zone dt $dt repulsion $range cells x $strength:" \
       "$(cut -d, -f4 "$run/run.txt") s"
done
/usr/bin/python3 "$here/plot_dkt.py" "$here/reference/dkt_uhlmann2005" \
  "$out/dkt_runs" "$out/dkt.csv" "$out/dkt.png"
