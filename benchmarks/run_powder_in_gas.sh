#!/usr/bin/env bash
# Powder spreading in argon against the same scene without gas, and the gas
# alone (the blade passing over the heap), doc/coupling.md:
#   benchmarks/run_powder_in_gas.sh [BUILD_DIR=build] [OUT_DIR=benchmarks/results/powder_in_gas] [RANKS=2] [RUNS="spread over"]
# -> OUT_DIR/powder_in_gas.csv, powder_in_gas.png (the runs in a temporary
# directory, or POWDER_IN_GAS_WORK_DIR). About 30 and 20 minutes on 2 ranks.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
/usr/bin/python3 "$here/powder_in_gas.py" "${1:-build}" \
  "${2:-$here/results/powder_in_gas}" "${3:-2}" "${4:-spread over}"
