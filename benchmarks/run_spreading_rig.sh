#!/usr/bin/env bash
# Multi-layer spreading rig against the measured layers of Gaboriault et al.
# (doc/powder_spreading.md): writes the rig's parameter file with
# scripts/make_spreading_rig.py, runs it and keeps layer_density.csv/.png, the
# log, the parameter file and cost.csv (particles, steps and wall time per layer,
# benchmarks/spreading_rig_cost.py) in OUT_DIR/NAME:
#   benchmarks/run_spreading_rig.sh [BUILD_DIR=build] [OUT_DIR=benchmarks/results] [NAME=spreading_rig] [RANKS=2] [-- generator options]
# e.g. benchmarks/run_spreading_rig.sh build benchmarks/results rig_ps3 2 -- --set PS3 --layers 3
# The run itself goes to SPREADING_RIG_WORK_DIR (default: a temporary directory).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=$(cd "${1:-build}" && pwd)
out=${2:-$here/results}
name=${3:-spreading_rig}
ranks=${4:-2}
shift $(( $# < 4 ? $# : 4 ))
[ "${1:-}" = "--" ] && shift
mkdir -p "$out/$name"
out=$(cd "$out/$name" && pwd)
work=${SPREADING_RIG_WORK_DIR:-$(mktemp -d)}
mkdir -p "$work"
/usr/bin/python3 "$here/../scripts/make_spreading_rig.py" --directory "$work/out" "$@" > "$work/rig.prm"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
start=$(date +%s)
mpirun -np "$ranks" "$build/meltdem" "$work/rig.prm" | tee "$work/log"
echo "wall seconds: $(( $(date +%s) - start )) on $ranks rank(s)" | tee -a "$work/log"
cp "$work/rig.prm" "$work/log" "$work/out/layer_density.csv" "$out/"
# particles, steps and wall time per layer
/usr/bin/python3 "$here/spreading_rig_cost.py" "$work/log" "$work/out/layer_density.csv" \
  "$work/out/statistics.csv" "$ranks" > "$out/cost.csv"
[ -f "$work/out/layer_density.png" ] && cp "$work/out/layer_density.png" "$out/"
echo "results in $out"
