#!/usr/bin/env bash
# Cost split of a coupled step: n x n disks falling in a closed box of fluid
# (benchmarks/coupled/make_cost_scene.py: 3 cells per radius, flow step 2 ms,
# DEM sub-steps from the DEM's stable step), for 64, 1024 and 9216 disks on
# 1 and 2 ranks. From the coupling's timer table (rank 0): flow solve, load
# integrals, obstacle exchange, DEM sub-steps, output, and the target ratio
# (exchange + DEM sub-steps) / flow solve.
#   benchmarks/run_coupled_cost.sh [BUILD_DIR=build] [OUT_DIR=benchmarks/results] [SIDES="8 32 96"] [STEPS=4]
# -> coupled_cost.{csv,png}. The 9216-disk case (1.5 M cells) takes about
# 20 minutes per rank count on this machine.
set -euo pipefail
build=$(realpath "${1:-build}")
out=$(realpath -m "${2:-benchmarks/results}")
sides=${3:-"8 32 96"}
steps=${4:-4}
here=$(dirname "$(realpath "$0")")
mkdir -p "$out"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
csv="$out/coupled_cost.csv"
echo "particles,ranks,cells,flow_steps,dem_substeps_per_flow_step,flow_solve_s,load_integrals_s,exchange_s,dem_substeps_s,output_s,total_s,exchange_plus_dem_over_flow_solve" > "$csv"
# the seconds of section $2 in the last timer table of log $1
section() { awk -v name="$2" -F'|' '
  /\| section/ { delete t }
  { gsub(/^ +| +$/, "", $2); if ($2 == name) { v = $4; gsub(/ s| /, "", v); t[name] = v } }
  END { print (name in t) ? t[name] : 0 }' "$1"; }
for n in $sides; do
  for ranks in 1 2; do
    dir="$work/n${n}_r$ranks"
    mkdir -p "$dir"
    /usr/bin/python3 "$here/coupled/make_cost_scene.py" "$n" "$steps" "$dir/run.prm"
    if [ "$ranks" -gt 1 ]; then run=(mpirun -np "$ranks" "$build/meltdem"); else run=("$build/meltdem"); fi
    (cd "$dir" && "${run[@]}" run.prm > log.txt 2>&1)
    cells=$(grep -m1 "flow mesh:" "$dir/log.txt" | sed 's/.*flow mesh: \([0-9]*\) cells.*/\1/')
    sub=$(grep -m1 "DEM sub-steps per flow step" "$dir/log.txt" | sed 's/.*s: \([0-9]*\) DEM sub-steps.*/\1/')
    f=$(section "$dir/log.txt" "flow solve")
    l=$(section "$dir/log.txt" "load integrals")
    x=$(section "$dir/log.txt" "exchange")
    d=$(section "$dir/log.txt" "DEM sub-steps")
    o=$(section "$dir/log.txt" "coupling output")
    t=$(section "$dir/log.txt" "total wall time")
    ratio=$(/usr/bin/python3 -c "print(f'{($x + $d) / $f:.4g}')")
    echo "$((n * n)),$ranks,$cells,$steps,$sub,$f,$l,$x,$d,$o,$t,$ratio" | tee -a "$csv"
  done
done
/usr/bin/python3 "$here/plot_coupled_cost.py" "$csv" "$out/coupled_cost.png"
