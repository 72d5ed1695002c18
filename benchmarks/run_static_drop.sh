#!/usr/bin/env bash
# Static drop (parameter_files/two_phase_static_drop.prm, to t = 0.25 s): per
# mesh and per normal treatment, the spurious currents (capillary number
# Ca = max |u| mu / sigma at the end) and the error of the pressure jump
# against Young-Laplace sigma/R = 4 Pa, with the wall time; CSV and PNG:
#   benchmarks/run_static_drop.sh [BUILD_DIR=build] [OUT_DIR=benchmarks/results] [REFINEMENTS="4 5 6"]
# "filtered" is the scene's file as it stands (normal and curvature filter
# 1), "unfiltered" the same with both filters 0 (the scheme before them),
# "wide" the scene's file with the profile twice as wide (interface width 2,
# eps = h: the pressure space resolves the balanced force's profile).
set -euo pipefail
build=$(realpath "${1:-build}")
out=${2:-benchmarks/results}
refinements=${3:-"4 5 6"}
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$out"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
csv="$work/static_drop.csv"
echo "variant,refinement,cells_per_diameter,steps,seconds,max_velocity,capillary_number,pressure_jump,error_jump" > "$csv"
for variant in unfiltered filtered wide; do
  filter=1 width=1
  [ "$variant" = unfiltered ] && filter=0
  [ "$variant" = wide ] && width=2
  for ref in $refinements; do
    sed -e "s/set refinements          = .*/set refinements          = $ref/" \
        -e "s/set normal filter          = .*/set normal filter          = $filter/" \
        -e "s/set curvature filter       = .*/set curvature filter       = $filter/" \
        -e "s/set interface width        = .*/set interface width        = $width/" \
        -e "s|set directory       = .*|set directory       = $work/run|" \
        "$here/../parameter_files/two_phase_static_drop.prm" > "$work/run.prm"
    grep -q "set normal filter          = $filter" "$work/run.prm"
    grep -q "set interface width        = $width" "$work/run.prm"
    rm -rf "$work/run"
    "$build/meltdem" "$work/run.prm" > "$work/run.log"
    # mu = 0.1, sigma = 1, R = 0.25 in the scene's file
    /usr/bin/python3 - "$work/run/statistics.csv" "$work/run/result.csv" "$variant" "$ref" >> "$csv" <<'PY'
import csv, sys
stats, result, variant, ref = sys.argv[1:5]
last = list(csv.DictReader(open(stats)))[-1]
res = list(csv.DictReader(open(result)))[0]
u, jump = float(last["max_velocity"]), float(last["pressure_difference"])
print("%s,%s,%d,%s,%s,%.4e,%.4e,%.6f,%.4e" % (
    variant, ref, 2 ** int(ref) // 2, res["steps"], res["seconds"], u,
    u * 0.1 / 1, jump, abs(jump - 4) / 4))
PY
    tail -1 "$csv"
  done
done
mv "$csv" "$out/static_drop.csv"
/usr/bin/python3 "$here/plot_static_drop.py" "$out/static_drop.csv" "$out/static_drop.png"
echo "wrote $out/static_drop.csv and static_drop.png"
