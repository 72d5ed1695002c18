"""Powder in gas (doc/coupling.md, "Powder spreading in gas"): runs
parameter_files/coupled_powder_spreading_gas_2d.prm and three variants and
writes OUT/powder_in_gas.csv (one row per run) and powder_in_gas.png (the
largest hydrodynamic force over weight per flow step):
- spread_gas: the scene as it is (the blade spreads the heap through argon);
- spread_dem: the same without gas (Problem/scene = dem, same seed);
- over_gas: the blade passes 100 um over the settled heap's top, so that it
  touches nothing: what moves, the gas alone moved;
- over_dem: the same without gas (nothing should move but settling).
A particle counts as displaced if it moved more than 1 um from the blade's
start to the end of the run.
usage: powder_in_gas.py BUILD_DIR OUT_DIR [RANKS=2] [RUNS="spread over"]"""
import csv
import math
import os
import re
import subprocess
import sys
import tempfile
import time

here = os.path.dirname(os.path.abspath(__file__))
build = os.path.abspath(sys.argv[1])
out = os.path.abspath(sys.argv[2])
ranks = sys.argv[3] if len(sys.argv) > 3 else "2"
runs = (sys.argv[4] if len(sys.argv) > 4 else "spread over").split()
os.makedirs(out, exist_ok=True)
work = os.environ.get("POWDER_IN_GAS_WORK_DIR") or tempfile.mkdtemp(
    prefix="powder_in_gas_")
os.makedirs(work, exist_ok=True)
scene = open(os.path.join(here, "..", "parameter_files",
                          "coupled_powder_spreading_gas_2d.prm")).read()
env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1",
           OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
blade_start = float(re.search(r"set motion start = (\S+)", scene).group(1))


def section(text, name):
    """Remove subsection NAME (top level) from TEXT."""
    return re.sub(r"(?ms)^subsection %s\n.*?^end\n" % re.escape(name), "",
                  text)


def variant(name, gas, blade_y=None, end_time=None, history=None):
    t = scene.replace("output/coupled_powder_spreading_gas_2d", "out")
    if not gas:
        t = t.replace("set scene     = coupled", "set scene     = dem")
        t = section(section(t, "Flow"), "Coupled scene")
    if blade_y is not None:
        t = re.sub(r"set point        = -0.0013, 0.0027",
                   "set point        = -0.0013, %.6g" % blade_y, t)
    if end_time is not None:
        t = re.sub(r"set end time  = \S+", "set end time  = %g" % end_time, t)
        t = re.sub(r"set motion end   = \S+", "set motion end   = %g" %
                   end_time, t)
    if history:
        t = t.replace("subsection Output\n",
                      "subsection Output\n  set history particle ids = %s\n"
                      "  set history interval     = 0.001\n" % history)
    d = os.path.join(work, name)
    os.makedirs(d, exist_ok=True)
    open(os.path.join(d, "run.prm"), "w").write(t)
    return d


def run(d, gas):
    launcher = ["mpirun", "-np", ranks] if gas else []
    start = time.time()
    with open(os.path.join(d, "log"), "w") as log:
        done = subprocess.run(launcher + [os.path.join(build, "meltdem"),
                                          "run.prm"], cwd=d, stdout=log,
                              stderr=subprocess.STDOUT, env=env)
    if done.returncode != 0:
        sys.exit("%s: exit %d (see %s/log)" % (d, done.returncode, d))
    return time.time() - start


def table(d, name):
    return list(csv.DictReader(open(os.path.join(d, "out", name))))


def displaced(d):
    """Particles that moved more than 1 um from the blade's start to the end,
    and the largest such distance [m]."""
    first, last = {}, {}
    for r in table(d, "history.csv"):
        t, i = float(r["time"]), r["id"]
        p = (float(r["x"]), float(r["y"]))
        if t <= blade_start + 5e-4:  # the row at the blade's start
            first[i] = p
        last[i] = p
    moves = [math.dist(first[i], last[i]) for i in first if i in last]
    return sum(1 for m in moves if m > 1e-6), max(moves, default=0.0)


# the particle count and the heap's top from a first DEM-only run
d = variant("probe", False, end_time=blade_start, history="0")
run(d, False)
n = int(float(table(d, "statistics.csv")[-1]["particles"]))
ids = ", ".join(str(i) for i in range(n))
d = variant("heap", False, end_time=blade_start, history=ids)
run(d, False)
rows = table(d, "history.csv")
last = max(float(r["time"]) for r in rows)
heap_top = max(float(r["y"]) for r in rows if float(r["time"]) == last) + 51e-6
blade_y = heap_top + 100e-6 + 0.0025
over_end = blade_start + 0.049  # the lowest point from -1.3 to 3.6 mm

rows = []
for name, gas, y, end in [("spread_gas", True, None, None),
                          ("spread_dem", False, None, None),
                          ("over_gas", True, blade_y, over_end),
                          ("over_dem", False, blade_y, over_end)]:
    if name.split("_")[0] not in runs:
        continue
    d = variant(name, gas, y, end, ids)
    seconds = run(d, gas)
    row = {"run": name, "gas": int(gas), "particles": n,
           "blade_lowest_point": (y - 0.0025) if y else 0.0002,
           "wall_seconds": round(seconds)}
    if name.startswith("spread"):
        m = table(d, "layer_metrics.csv")[-1]
        row["packing_fraction"] = m["packing_fraction"]
        row["uncovered_fraction"] = m["uncovered_fraction"]
    count, largest = displaced(d)
    row["displaced_over_1um"] = count
    row["largest_displacement"] = "%.4g" % largest
    if gas:
        c = table(d, "coupling.csv")
        ratio = [float(r["largest_hydrodynamic_force_over_weight"])
                 for r in c[1:]]
        during = [float(r["largest_hydrodynamic_force_over_weight"])
                  for r in c[1:] if float(r["time"]) > blade_start]
        row["largest_force_over_weight"] = "%.4g" % max(ratio)
        row["median_largest_force_over_weight_blade_moving"] = \
            "%.4g" % sorted(during)[len(during) // 2]
        row["flow_iterations_median"] = sorted(
            int(float(r["flow_iterations"])) for r in c[1:])[len(c) // 2]
    rows.append(row)
    print(row, flush=True)

columns = []
for r in rows:
    columns += [k for k in r if k not in columns]
with open(os.path.join(out, "powder_in_gas.csv"), "w") as f:
    w = csv.DictWriter(f, columns)
    w.writeheader()
    w.writerows(rows)

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    sys.exit("no matplotlib: powder_in_gas.png not written")
fig, ax = plt.subplots(figsize=(7, 4))
for name, label in [("spread_gas", "blade spreading the heap (200 um gap)"),
                    ("over_gas", "blade 100 um over the heap")]:
    if name.split("_")[0] not in runs:
        continue
    c = table(os.path.join(work, name), "coupling.csv")[1:]
    ax.semilogy([1e3 * float(r["time"]) for r in c],
                [float(r["largest_hydrodynamic_force_over_weight"]) for r in c],
                label=label)
ax.axvline(1e3 * blade_start, color="gray", lw=0.8, ls="--")
ax.set_xlabel("t [ms] (dashed: the blade starts)")
ax.set_ylabel("largest |F_h| / (m g) per flow step")
ax.set_title("Ti-6Al-4V powder in argon, 2D, %d disks" % n)
ax.legend()
fig.tight_layout()
fig.savefig(os.path.join(out, "powder_in_gas.png"), dpi=120)
