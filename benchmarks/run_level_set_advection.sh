#!/usr/bin/env bash
# Level-set advection benchmarks (parameter_files/level_set_single_vortex.prm
# and level_set_zalesak.prm): area change and L1 shape error against wall
# time per refinement, with and without reinitialisation; CSV and PNG:
#   benchmarks/run_level_set_advection.sh [BUILD_DIR=build] [OUT_DIR=benchmarks/results] [REFINEMENTS="4 5 6"]
set -euo pipefail
build=$(realpath "${1:-build}")
out=${2:-benchmarks/results}
refinements=${3:-"4 5 6"}
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$out"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
csv="$work/level_set_advection.csv"
echo "case,refinement,reinitialization_steps,cells,dofs,steps,seconds,seconds_per_dof_step,relative_volume_change,l1_shape_error,relative_l1_shape_error" > "$csv"
for case in single_vortex zalesak; do
  for reinit in 0 1; do
    for ref in $refinements; do
      sed -e "s/set refinements  = .*/set refinements  = $ref/" \
          -e "s/set reinitialization steps .*/set reinitialization steps = $reinit/" \
          -e "s|set directory    = .*|set directory    = $work/run|" \
          -e "s/set vtu interval = .*/set vtu interval = 0/" \
          "$here/../parameter_files/level_set_$case.prm" > "$work/run.prm"
      rm -rf "$work/run"
      "$build/meltdem" "$work/run.prm" > "$work/run.log"
      # result.csv: cells,dofs,h_min,epsilon,steps,seconds,volume change,L1,relative L1
      IFS=, read -r cells dofs h eps steps seconds dv l1 rl1 < <(tail -1 "$work/run/result.csv")
      per=$(/usr/bin/python3 -c "print('%.3e' % ($seconds / ($steps * $dofs)))")
      echo "$case,$ref,$reinit,$cells,$dofs,$steps,$seconds,$per,$dv,$l1,$rl1" | tee -a "$csv"
    done
  done
done
mv "$csv" "$out/level_set_advection.csv"
/usr/bin/python3 "$here/plot_level_set_advection.py" "$out/level_set_advection.csv" "$out/level_set_advection.png"
echo "wrote $out/level_set_advection.csv and .png"
