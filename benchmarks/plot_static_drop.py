"""Static drop: capillary number of the spurious currents and error of the
pressure jump against wall time, one curve per normal treatment.
usage: plot_static_drop.py static_drop.csv out.png"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

rows = list(csv.DictReader(open(sys.argv[1])))
fig, ax = plt.subplots(1, 2, figsize=(11, 4.5))
for variant in sorted({r["variant"] for r in rows}):
    sel = [r for r in rows if r["variant"] == variant]
    t = [float(r["seconds"]) for r in sel]
    for a, key in zip(ax, ["capillary_number", "error_jump"]):
        a.loglog(t, [float(r[key]) for r in sel], "o-", label=variant)
        for r, x in zip(sel, t):
            a.annotate("%s/D" % r["cells_per_diameter"], (x, float(r[key])),
                       fontsize=8)
ax[0].axhline(1e-5, color="k", ls="--", lw=0.8, label="target Ca 1e-5")
ax[0].set_ylabel("Ca = max|u| mu / sigma at t = 0.25")
ax[1].set_ylabel("|dp - sigma/R| / (sigma/R)")
for a in ax:
    a.set_xlabel("wall time [s] (one core)")
    a.grid(True, which="both", alpha=0.3)
    a.legend(fontsize=8)
fig.suptitle("Static drop (R = 0.25, Laplace number 50), cells per diameter "
             "annotated")
fig.tight_layout()
fig.savefig(sys.argv[2], dpi=120)
