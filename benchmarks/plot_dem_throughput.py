"""Plots the CSV of dem_throughput: particle-steps per second and memory per
particle of MeltDEM and LIGGGHTS on the static bed against the particle
count, and the speed ratio of every workload.
  /usr/bin/python3 plot_dem_throughput.py dem_throughput.csv dem_throughput.png"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt


def num(text):
    return float(text) if text not in ("", None) else None


rows = list(csv.DictReader(open(sys.argv[1])))
sc = [r for r in rows if r["workload"] == "sc_bed"]
n = [num(r["particles"]) for r in sc]

fig, axes = plt.subplots(1, 3, figsize=(14, 4.2))
def panel(ax, key, peer_key, ylabel):
    """MeltDEM's and (if measured) LIGGGHTS's value of one column against the bed size."""
    ax.plot(n, [num(r[key]) for r in sc], "o-", label="MeltDEM")
    peer = [(x, num(r[peer_key])) for x, r in zip(n, sc) if num(r[peer_key])]
    if peer:
        ax.plot(*zip(*peer), "s--", label="LIGGGHTS 3.8")
    ax.set_xscale("log")
    ax.set_xlabel("particles (static simple-cubic bed)")
    ax.set_ylabel(ylabel)
    ax.set_ylim(bottom=0)
    ax.legend()


panel(axes[0], "particle_steps_per_second", "peer_particle_steps_per_second",
      "particle-steps per second (one core)")
panel(axes[1], "bytes_per_particle", "peer_bytes_per_particle",
      "peak memory per particle [bytes]")

ax = axes[2]
rated = [r for r in rows if num(r["ratio"])]
labels = [f'{r["workload"]}\n{int(num(r["particles"]))}' for r in rated]
ax.bar(range(len(rated)), [num(r["ratio"]) for r in rated])
ax.axhline(1.0, color="k", lw=0.8)
ax.axhline(1.5, color="C3", lw=0.8, ls=":", label="target 1.5 (static bed)")
ax.set_xticks(range(len(rated)))
ax.set_xticklabels(labels, rotation=60, ha="right", fontsize=7)
ax.set_ylabel("MeltDEM / LIGGGHTS speed")
ax.legend(fontsize=8)
for a in axes:
    a.grid(alpha=0.3)
fig.suptitle("DEM throughput against LIGGGHTS, same workloads, same run (medians)")
fig.tight_layout()
fig.savefig(sys.argv[2], dpi=120)
