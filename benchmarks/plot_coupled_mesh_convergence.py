"""Errors of the coupled settling disk against the cells per diameter and the
wall time (rows of run_coupled_mesh_convergence.sh), against the finest mesh,
with the observed orders between neighbouring meshes.
  /usr/bin/python3 plot_coupled_mesh_convergence.py rows.csv out.csv out.png"""
import csv
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

rows = sorted(csv.DictReader(open(sys.argv[1])),
              key=lambda r: float(r["cells_per_diameter"]))
ref = rows[-1]
out = []
for r in rows[:-1]:
    ev = abs(float(r["velocity"]) - float(ref["velocity"])) / abs(float(ref["velocity"]))
    ey = abs(float(r["height"]) - float(ref["height"])) / abs(0.6 - float(ref["height"]))
    out.append(dict(r, velocity_error=ev, height_error=ey))
for a, b in zip(out, out[1:]):
    ratio = float(b["cells_per_diameter"]) / float(a["cells_per_diameter"])
    for key in ("velocity", "height"):
        if a[key + "_error"] > 0 and b[key + "_error"] > 0:
            b[key + "_order"] = math.log(a[key + "_error"] / b[key + "_error"]) / math.log(ratio)
keys = ["cells_per_diameter", "cells", "velocity", "height", "wall_seconds",
        "velocity_error", "height_error", "velocity_order", "height_order"]
with open(sys.argv[2], "w") as f:
    f.write(",".join(keys) + "\n")
    for r in out + [ref]:
        f.write(",".join(str(r.get(k, "")) for k in keys) + "\n")
fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 4.5))
n = [float(r["cells_per_diameter"]) for r in out]
t = [float(r["wall_seconds"]) for r in out]
for key, label in [("velocity_error", "velocity at t = 0.2 s"),
                   ("height_error", "distance fallen by t = 0.2 s")]:
    e = [r[key] for r in out]
    ax.loglog(n, e, "o-", label=label)
    bx.loglog(t, e, "o-", label=label)
ax.loglog(n, [out[0]["velocity_error"] * (n[0] / x) for x in n], "k:", lw=0.8, label="order 1")
ax.loglog(n, [out[0]["velocity_error"] * (n[0] / x) ** 2 for x in n], "k--", lw=0.8, label="order 2")
ax.set_xlabel("cells per diameter")
ax.set_ylabel("relative error against %s cells per diameter" % ref["cells_per_diameter"])
bx.set_xlabel("wall time, one core [s]")
ax.set_title("coupled settling disk (2D, density ratio 2, dt 5 ms)")
for a in (ax, bx):
    a.grid(alpha=0.3, which="both")
    a.legend(fontsize=8)
fig.tight_layout()
fig.savefig(sys.argv[3], dpi=120)
