"""Plot benchmarks/obstacle_iterations CSV: the FGMRES iterations per BDF
step (median of three) over the obstacle-free step's, against the number of
moving spheres, per penalty and mode, with the target ratio 2.
usage: plot_obstacle_iterations.py CSV PNG"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

rows = list(csv.DictReader(open(sys.argv[1])))
fig, ax = plt.subplots(figsize=(6, 4))
for penalty in sorted({r["penalty"] for r in rows}):
    for mode, marker in (("carried", "o"), ("slip", "s")):
        sel = [r for r in rows if r["penalty"] == penalty and
               r["mode"] == mode and int(r["obstacles"]) > 0]
        if not sel:
            continue
        ax.plot([int(r["obstacles"]) for r in sel],
                [float(r["ratio_to_obstacle_free"]) for r in sel],
                marker=marker, label="penalty %s, %s" % (penalty, mode))
ax.axhline(2, color="k", ls="--", lw=1, label="target: 2x obstacle-free")
ax.set_xscale("log")
ax.set_xlabel("moving spheres")
ax.set_ylabel("FGMRES iterations / obstacle-free")
ax.set_title("16^3 Q2/Q1 cells, BDF2, dt = 0.01 s, vortex U = 1 m/s")
ax.grid(True, which="both", alpha=0.3)
ax.legend(fontsize=8)
fig.tight_layout()
fig.savefig(sys.argv[2], dpi=120)
