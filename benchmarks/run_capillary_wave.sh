#!/usr/bin/env bash
# Standing waves against linear theory, per mesh with the wall time; CSV, the
# amplitude series of each run and a PNG:
#   benchmarks/run_capillary_wave.sh [BUILD_DIR=build] [OUT_DIR=benchmarks/results] [MESHES="4 5"] [CASE=capillary] [AMPLITUDE]
# CASE capillary (parameter_files/two_phase_capillary_wave.prm, ->
# capillary_wave.*): the RMS error of the amplitude against Prosperetti's
# (1981) solution over omega0 t = 0-25, the period and the damping rate.
# CASE melt_pool (two_phase_melt_pool.prm, -> melt_pool_wave.*): the period
# and damping rate against the box's viscous normal mode; AMPLITUDE [m]
# replaces the scene's 50 um (small amplitude: linear theory applies).
# A mesh is R (the scene's coarse cells refined R times), R+L (and L levels
# more where the interface is) or R+L:B (and the refined band widened by B
# cell layers, 'Level set/refinement band layers'), e.g. "4 5 4+1 4+2:4".
# Beside each run's amplitude series, budget_MESH.csv: its energy budget per
# half period (benchmarks/capillary_wave_budget.py).
# (benchmarks/capillary_wave_measures.py, capillary_wave_theory.py)
set -euo pipefail
build=$(realpath "${1:-build}")
out=${2:-benchmarks/results}
meshes=${3:-"4 5"}
case=${4:-capillary}
amplitude=${5:-}
here=$(cd "$(dirname "$0")" && pwd)
case $case in
  capillary) name=capillary_wave prm=two_phase_capillary_wave.prm ;;
  melt_pool) name=melt_pool_wave prm=two_phase_melt_pool.prm ;;
  *) echo "run_capillary_wave.sh: CASE '$case' is neither capillary nor melt_pool" >&2; exit 2 ;;
esac
mkdir -p "$out/${name}_runs"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
csv="$work/$name.csv"
echo "mesh,interface_levels,cells,h,steps,seconds,relative_volume_change,a0,rms_error,period,period_reference,period_error,damping,damping_reference,damping_error" > "$csv"
for mesh in $meshes; do
  if [[ $mesh =~ ^([0-9]+)(\+([0-9]+)(:([0-9]+))?)?$ ]]; then
    ref=${BASH_REMATCH[1]} levels=${BASH_REMATCH[3]:-0} layers=${BASH_REMATCH[5]:-0}
  else
    echo "run_capillary_wave.sh: mesh '$mesh' is neither R, R+L nor R+L:B" >&2
    exit 2
  fi
  sed -e "/set interface refinements/d" \
      -e "s/set refinements          = .*/set refinements          = $ref\n    set interface refinements = $levels/" \
      -e "s|set directory    = .*|set directory    = $work/run|" \
      -e "s/set vtu interval = .*/set vtu interval = 0/" \
      -e "/set refinement band layers/d" \
      -e "s/^  set degree  *= \(.*\)/  set degree = \1\n  set refinement band layers = $layers/" \
      "$here/../parameter_files/$prm" > "$work/run.prm"
  if [ -n "$amplitude" ]; then
    sed -i "s/set amplitude    = .*/set amplitude    = $amplitude/" "$work/run.prm"
  fi
  rm -rf "$work/run"
  "$build/meltdem" "$work/run.prm" > "$work/run.log"
  cp "$work/run/statistics.csv" "$out/${name}_runs/statistics_$mesh.csv"
  # result.csv: cells,h_min,epsilon,steps,seconds,volume change,...
  IFS=, read -r cells h eps steps seconds dv rest < <(tail -1 "$work/run/result.csv")
  measures=$(/usr/bin/python3 "$here/capillary_wave_measures.py" "$case" "$work/run/statistics.csv")
  echo "$mesh,$levels,$cells,$h,$steps,$seconds,$dv,$measures" | tee -a "$csv"
  # the energy budget per half period (capillary_wave_budget.py)
  /usr/bin/python3 "$here/capillary_wave_budget.py" "$case" "$work/run/statistics.csv" > "$out/${name}_runs/budget_$mesh.csv"
done
mv "$csv" "$out/$name.csv"
/usr/bin/python3 "$here/plot_capillary_wave.py" "$case" "$out/$name.csv" "$out/${name}_runs" "$out/$name.png"
echo "wrote $out/$name.csv, ${name}_runs/ and $name.png"
