#!/usr/bin/python3
"""Plot a spread-layer profile (layer_profile.csv of a MeltDEM run with
'Layer analysis/enabled = true'): surface height, packing fraction and
uncovered share of the substrate along the track.
usage: plot_layer_profile.py layer_profile.csv layer_profile.png"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

rows = list(csv.DictReader(open(sys.argv[1])))
x = [1e3 * float(r["x"]) for r in rows]
fig, axes = plt.subplots(3, 1, figsize=(8, 7), sharex=True)
axes[0].plot(x, [1e6 * float(r["surface_height"]) for r in rows], "-o", ms=3)
axes[0].set_ylabel("surface height [um]")
axes[1].plot(x, [float(r["packing_fraction"]) for r in rows], "-o", ms=3, color="C1")
axes[1].set_ylabel("packing fraction")
axes[2].plot(x, [100 * float(r["uncovered_fraction"]) for r in rows], "-o", ms=3, color="C3")
axes[2].set_ylabel("uncovered [%]")
axes[2].set_xlabel("position along the track [mm]")
for a in axes:
    a.grid(True, alpha=0.3)
fig.suptitle("Spread powder layer")
fig.tight_layout()
fig.savefig(sys.argv[2], dpi=110)
