#!/usr/bin/env bash
# Stokes drag of a Brinkman sphere in a spherical container (the scene
# parameter_files/flow_sphere_fixed.prm): drag error against wall time over
# mesh (global + near-sphere refinements) and penalty, CSV and PNG:
#   benchmarks/run_sphere_drag.sh [BUILD_DIR=build] [OUT_DIR=benchmarks/results] [CONFIGS]
# CONFIGS: "refinements:sphere_refinements:penalty ..." (default below).
# Exact: F = 6 pi mu a U K, K the wall factor of a/b (Cunningham 1910,
# Williams 1915), a = 0.25, b = 1, mu = U = 1: 9.9193 N.
set -euo pipefail
build=$(realpath "${1:-build}")
out=${2:-benchmarks/results}
configs=${3:-"1:2:1e-6 1:2:1e-7 2:1:1e-6 2:1:1e-7 2:2:1e-6 2:2:1e-7"}
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$out"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
csv="$work/sphere_drag.csv"
exact=$(/usr/bin/python3 -c "
import math
a, b = 0.25, 1.0; l = a / b
K = (1 - l**5) / (1 - 2.25*l + 2.5*l**3 - 2.25*l**5 + l**6)
print(repr(6 * math.pi * a * K))")
echo "refinements,sphere_refinements,penalty,cells,seconds,drag,exact,relative_error" | tee "$csv"
for c in $configs; do
  IFS=: read -r ref sref eta <<< "$c"
  sed -e "s/^  set penalty .*/  set penalty        = $eta/" \
      -e "s|set directory = .*|set directory = $work/run|" \
      "$here/../parameter_files/flow_sphere_fixed.prm" > "$work/run.prm"
  # the obstacle block's "refinements" line (indented deeper) gets sref
  /usr/bin/python3 - "$work/run.prm" "$ref" "$sref" <<'PY'
import re, sys
p, ref, sref = sys.argv[1], sys.argv[2], sys.argv[3]
s = open(p).read()
geo, rest = s.split("subsection Obstacles", 1)
geo = re.sub(r"set refinements\s*=\s*\d+", "set refinements = " + ref, geo)
rest = re.sub(r"set refinements\s*=\s*\d+", "set refinements = " + sref, rest, count=1)
open(p, "w").write(geo + "subsection Obstacles" + rest)
PY
  start=$(date +%s.%N)
  "$build/meltdem" "$work/run.prm" > "$work/run.log"
  end=$(date +%s.%N)
  cells=$(grep -o "[0-9]* cells" "$work/run.log" | head -1 | cut -d' ' -f1)
  drag=$(tail -1 "$work/run/forces.csv" | cut -d, -f2)
  /usr/bin/python3 -c "
s, e, F, X = $start, $end, $drag, $exact
print('$ref,$sref,$eta,$cells,%.2f,%.6f,%.6f,%.5f' % (e - s, F, X, (F - X) / X))" | tee -a "$csv"
done
mv "$csv" "$out/sphere_drag.csv"
/usr/bin/python3 "$here/plot_sphere_drag.py" "$out/sphere_drag.csv" "$out/sphere_drag.png"
echo "wrote $out/sphere_drag.csv and .png"
