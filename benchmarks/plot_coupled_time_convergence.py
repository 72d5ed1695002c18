"""Errors of the coupled settling disk against the flow time step and the wall
time (rows of run_coupled_time_convergence.sh), with the observed orders.
  /usr/bin/python3 plot_coupled_time_convergence.py rows.csv out.csv out.png"""
import csv
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

rows = sorted(csv.DictReader(open(sys.argv[1])), key=lambda r: -float(r["flow_time_step"]))
ref = rows[-1]
out = []
for r in rows[:-1]:
    ev = abs(float(r["velocity"]) - float(ref["velocity"])) / abs(float(ref["velocity"]))
    ey = abs(float(r["height"]) - float(ref["height"])) / abs(0.6 - float(ref["height"]))
    out.append(dict(r, velocity_error=ev, height_error=ey))
for a, b in zip(out, out[1:]):
    ratio = float(a["flow_time_step"]) / float(b["flow_time_step"])
    b["velocity_order"] = math.log(a["velocity_error"] / b["velocity_error"]) / math.log(ratio)
    b["height_order"] = math.log(a["height_error"] / b["height_error"]) / math.log(ratio)
keys = ["flow_time_step", "dem_substeps", "velocity", "height", "wall_seconds",
        "velocity_error", "height_error", "velocity_order", "height_order"]
with open(sys.argv[2], "w") as f:
    f.write(",".join(keys) + "\n")
    for r in out + [ref]:
        f.write(",".join(str(r.get(k, "")) for k in keys) + "\n")
fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 4.5))
dt = [float(r["flow_time_step"]) for r in out]
t = [float(r["wall_seconds"]) for r in out]
for key, label in [("velocity_error", "velocity at t = 0.2 s"),
                   ("height_error", "distance fallen by t = 0.2 s")]:
    e = [r[key] for r in out]
    ax.loglog(dt, e, "o-", label=label)
    bx.loglog(t, e, "o-", label=label)
ax.loglog(dt, [out[0]["velocity_error"] * (x / dt[0]) for x in dt], "k:", lw=0.8, label="order 1")
ax.loglog(dt, [out[0]["velocity_error"] * (x / dt[0]) ** 2 for x in dt], "k--", lw=0.8, label="order 2")
ax.set_xlabel("flow time step [s]")
ax.set_ylabel("relative error against dt = %s s" % ref["flow_time_step"])
bx.set_xlabel("wall time, one core [s]")
ax.set_title("coupled settling disk (2D, density ratio 2)")
for a in (ax, bx):
    a.grid(alpha=0.3, which="both")
    a.legend(fontsize=8)
fig.tight_layout()
fig.savefig(sys.argv[3], dpi=120)
