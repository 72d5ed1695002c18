"""Plots the powder-spreading trend CSV of run_spreading_trend.sh:
packing fraction and uncovered substrate against blade speed (at the base gap)
and against gap (at the base speed).
  /usr/bin/python3 plot_spreading_trend.py spreading_trend.csv spreading_trend.png"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

rows = [{k: float(v) for k, v in r.items()} for r in csv.DictReader(open(sys.argv[1]))]
base_speed, base_gap = 0.1, 0.0002
by_speed = sorted((r for r in rows if abs(r["gap"] - base_gap) < 1e-9), key=lambda r: r["blade_speed"])
by_gap = sorted((r for r in rows if abs(r["blade_speed"] - base_speed) < 1e-9), key=lambda r: r["gap"])

fig, axes = plt.subplots(2, 2, figsize=(9, 6.5), sharey="row")
for col, (series, key, label, scale) in enumerate(
    [(by_speed, "blade_speed", "blade speed [m/s] (gap 200 um)", 1.0),
     (by_gap, "gap", "gap [um] (blade speed 0.1 m/s)", 1e6)]):
    x = [r[key] * scale for r in series]
    axes[0, col].plot(x, [r["packing_fraction"] for r in series], "o-")
    axes[1, col].plot(x, [100 * r["uncovered_fraction"] for r in series], "s-", color="C3")
    axes[1, col].set_xlabel(label)
    for ax in axes[:, col]:
        ax.grid(alpha=0.3)
axes[0, 0].set_ylabel("packing fraction of the layer")
axes[1, 0].set_ylabel("uncovered substrate [%]")
fig.suptitle("Powder spreading: layer quality against blade speed and gap")
fig.tight_layout()
fig.savefig(sys.argv[2], dpi=120)
