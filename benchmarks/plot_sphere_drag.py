"""Drag error of a Brinkman sphere against wall time (CSV of run_sphere_drag.sh):
one line per penalty, one point per mesh.
  /usr/bin/python3 plot_sphere_drag.py sphere_drag.csv out.png"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

rows = []
for r in csv.DictReader(open(sys.argv[1])):
    # the same mesh reached by two refinement paths: plot it once
    if not any(q["cells"] == r["cells"] and q["penalty"] == r["penalty"] for q in rows):
        rows.append(r)
fig, ax = plt.subplots(figsize=(6.5, 4.5))
for eta in sorted({r["penalty"] for r in rows}, key=float):
    sel = sorted((r for r in rows if r["penalty"] == eta), key=lambda r: float(r["seconds"]))
    t = [float(r["seconds"]) for r in sel]
    e = [abs(float(r["relative_error"])) for r in sel]
    ax.loglog(t, e, "o-", label=f"penalty eta = {eta} s")
    for r, x, y in zip(sel, t, e):
        sign = "+" if float(r["relative_error"]) > 0 else "-"
        ax.annotate(f"{r['cells']} cells ({sign})", (x, y), fontsize=7,
                    textcoords="offset points", xytext=(4, 4))
ax.axhline(0.02, color="k", lw=0.8, ls="--", label="2% target")
ax.set_xlabel("wall time, one core [s]")
ax.set_ylabel("|drag error| relative to 6 pi mu a U K")
ax.set_title("Brinkman sphere in a spherical container (Stokes)")
ax.grid(alpha=0.3, which="both")
ax.legend(fontsize=8)
fig.tight_layout()
fig.savefig(sys.argv[2], dpi=120)
