#!/usr/bin/env bash
# Runs the DEM throughput benchmark against LIGGGHTS (when installed) and plots it:
#   benchmarks/run_dem_throughput.sh [BUILD_DIR=build] [OUT_DIR=benchmarks/results] [ARGS...]
# ARGS go to dem_throughput (e.g. --repeats 5 --sizes 20,40). The full run
# (sizes 8e3 ... 1e6, 3 repeats, pour bed, 2 ranks) takes about half an hour.
set -euo pipefail
build=${1:-build}
out=${2:-benchmarks/results}
shift $(( $# > 2 ? 2 : $# ))
mkdir -p "$out"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
tmp=$(mktemp "$out/dem_throughput.csv.XXXXXX")
"$build/benchmarks/dem_throughput" "$@" > "$tmp" 2> >(tee "$out/dem_throughput.log" >&2)
mv "$tmp" "$out/dem_throughput.csv"
cat "$out/dem_throughput.csv"
/usr/bin/python3 "$(dirname "$0")/plot_dem_throughput.py" "$out/dem_throughput.csv" "$out/dem_throughput.png"
echo "wrote $out/dem_throughput.csv, .log (parallel efficiency) and .png"
