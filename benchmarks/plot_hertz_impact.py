#!/usr/bin/python3
"""Plot benchmarks/hertz_impact_convergence CSV: error against time step and
against run time. usage: plot_hertz_impact.py IN.csv OUT.png"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

rows = list(csv.DictReader(open(sys.argv[1])))
col = lambda k: [float(r[k]) for r in rows]
dt, seconds = col("dt"), col("seconds")
series = [("peak_force_error", "peak force"), ("max_overlap_error", "max overlap"),
          ("duration_error", "contact duration"),
          ("restitution_error_hertz", "restitution e=0.5 (hertz)"),
          ("restitution_error_non_attractive", "restitution e=0.5 (non-attractive)")]
fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.5))
for key, label in series:
    err = [max(e, 1e-16) for e in col(key)]
    a.loglog(dt, err, "o-", label=label)
    b.loglog(seconds, err, "o-", label=label)
ref = [col("peak_force_error")[0] * (d / dt[0]) ** 2 for d in dt]
a.loglog(dt, ref, "k--", label="second order")
a.set_xlabel("time step dt [s]")
b.set_xlabel("wall time of one run (three impacts) [s]")
for ax in (a, b):
    ax.set_ylabel("relative error")
    ax.grid(True, which="both", alpha=0.3)
a.legend(fontsize=8)
fig.suptitle("Hertz impact of two spheres (R = 1 mm, E = 100 MPa, v = 1 m/s)")
fig.tight_layout()
fig.savefig(sys.argv[2], dpi=120)
