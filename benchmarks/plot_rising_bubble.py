"""Rising bubble: errors against wall time (left), the circularity and rise
velocity histories per mesh against the reference extrema (right).
usage: plot_rising_bubble.py rising_bubble.csv RUNS_DIR out.png"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

summary, runs, png = sys.argv[1:4]
rows = list(csv.DictReader(open(summary)))
fig, ax = plt.subplots(1, 3, figsize=(15, 4.5))
t = [float(r["seconds"]) for r in rows]
for key, label in [("error_circularity", "min circularity"),
                   ("error_rise_velocity", "max rise velocity"),
                   ("error_height", "centroid height at t = 3"),
                   ("largest_error", "largest")]:
    ax[0].loglog(t, [float(r[key]) for r in rows], "o-", label=label)
for r, x in zip(rows, t):
    ax[0].annotate("%s cells" % r["cells"], (x, float(r["largest_error"])),
                   fontsize=8)
ax[0].set_xlabel("wall time [s] (one core)")
ax[0].set_ylabel("relative error vs Hysing et al. (2009)")
ax[0].legend(fontsize=8)
ax[0].grid(True, which="both", alpha=0.3)
for r in rows:
    data = list(csv.DictReader(open("%s/statistics_refinement_%s.csv" %
                                    (runs, r["refinement"]))))
    time = [float(d["time"]) for d in data]
    ax[1].plot(time, [float(d["circularity"]) for d in data],
               label="%s cells" % r["cells"])
    ax[2].plot(time, [float(d["rise_velocity"]) for d in data],
               label="%s cells" % r["cells"])
ax[1].plot([1.9], [0.9013], "k*", markersize=10, label="reference minimum")
ax[2].plot([0.921], [0.2417], "k*", markersize=10, label="reference maximum")
reference = os.path.join(os.path.dirname(os.path.abspath(__file__)),
                         "reference", "hysing_tc1_rise_velocity.csv")
points = list(csv.DictReader(line for line in open(reference)
                             if not line.startswith("#")))
ax[2].plot([float(p["time"]) for p in points],
           [float(p["rise_velocity"]) for p in points], "ko", mfc="none",
           label="Hysing et al. (2009), read off the figure")
ax[1].set_xlabel("t [s]")
ax[1].set_ylabel("circularity")
ax[2].set_xlabel("t [s]")
ax[2].set_ylabel("rise velocity [m/s]")
for a in ax[1:]:
    a.legend(fontsize=8)
    a.grid(True, alpha=0.3)
fig.suptitle("Rising bubble, Hysing et al. test case 1 (Q2/Q1 flow, Q2 "
             "conservative level set)")
fig.tight_layout()
fig.savefig(png, dpi=120)
