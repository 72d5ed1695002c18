"""Errors of the coupled settling disk against a resolution (the flow time
step, or the cells per diameter) and the wall time, against the finest run,
with the observed orders between neighbouring runs (rows of
run_coupled_time_convergence.sh or run_coupled_mesh_convergence.sh).
  /usr/bin/python3 plot_coupled_convergence.py time|mesh rows.csv out.csv out.png"""
import csv
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

mode = sys.argv[1]
# the resolution column, and the factor by which a run is finer than another
key, extra, label, title = {
    "time": ("flow_time_step", "dem_substeps", "flow time step [s]",
             "coupled settling disk (2D, density ratio 2)"),
    "mesh": ("cells_per_diameter", "cells", "cells per diameter",
             "coupled settling disk (2D, density ratio 2, dt 5 ms)"),
}[mode]
finer = (lambda a, b: float(a) / float(b)) if mode == "time" else \
        (lambda a, b: float(b) / float(a))
rows = sorted(csv.DictReader(open(sys.argv[2])),
              key=lambda r: (-1 if mode == "time" else 1) * float(r[key]))
ref = rows[-1]
out = []
for r in rows[:-1]:
    ev = abs(float(r["velocity"]) - float(ref["velocity"])) / abs(float(ref["velocity"]))
    ey = abs(float(r["height"]) - float(ref["height"])) / abs(0.6 - float(ref["height"]))
    out.append(dict(r, velocity_error=ev, height_error=ey))
for a, b in zip(out, out[1:]):
    ratio = finer(a[key], b[key])
    for q in ("velocity", "height"):
        if a[q + "_error"] > 0 and b[q + "_error"] > 0:
            b[q + "_order"] = math.log(a[q + "_error"] / b[q + "_error"]) / math.log(ratio)
keys = [key, extra, "velocity", "height", "wall_seconds", "velocity_error",
        "height_error", "velocity_order", "height_order"]
with open(sys.argv[3], "w") as f:
    f.write(",".join(keys) + "\n")
    for r in out + [ref]:
        f.write(",".join(str(r.get(k, "")) for k in keys) + "\n")
fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 4.5))
x = [float(r[key]) for r in out]
t = [float(r["wall_seconds"]) for r in out]
for q, name in [("velocity_error", "velocity at t = 0.2 s"),
                ("height_error", "distance fallen by t = 0.2 s")]:
    e = [r[q] for r in out]
    ax.loglog(x, e, "o-", label=name)
    bx.loglog(t, e, "o-", label=name)
for order, style in ((1, "k:"), (2, "k--")):
    ax.loglog(x, [out[0]["velocity_error"] / finer(out[0][key], v) ** order for v in x],
              style, lw=0.8, label="order %d" % order)
ax.set_xlabel(label)
ax.set_ylabel("relative error against %s = %s" % (key, ref[key]))
bx.set_xlabel("wall time, one core [s]")
ax.set_title(title)
for a in (ax, bx):
    a.grid(alpha=0.3, which="both")
    a.legend(fontsize=8)
fig.tight_layout()
fig.savefig(sys.argv[4], dpi=120)
