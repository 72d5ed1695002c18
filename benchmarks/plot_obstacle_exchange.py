"""Obstacle exchange cost against one flow step (CSV of run_obstacle_exchange.sh):
left, the seconds of each part per obstacle count; right, the overhead
(exchange + set obstacles + loads) as a share of the flow step.
  /usr/bin/python3 plot_obstacle_exchange.py obstacle_exchange.csv out.png"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

rows = [r for r in csv.DictReader(open(sys.argv[1])) if int(r["obstacles"]) > 0]
fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 4.5))
styles = {"1": "o-", "2": "s--"}
for ranks in sorted({r["ranks"] for r in rows}):
    sel = sorted((r for r in rows if r["ranks"] == ranks), key=lambda r: int(r["obstacles"]))
    n = [int(r["obstacles"]) for r in sel]
    for key, label in [("exchange_seconds", "exchange"), ("set_seconds", "set obstacles"),
                       ("loads_seconds", "partial loads"), ("step_seconds", "flow step")]:
        ax.loglog(n, [float(r[key]) for r in sel], styles.get(ranks, "x-"),
                  label=f"{label}, {ranks} rank(s)")
    bx.semilogx(n, [100 * float(r["overhead_ratio"]) for r in sel], styles.get(ranks, "x-"),
                label=f"{ranks} rank(s)")
ax.set_xlabel("obstacles")
ax.set_ylabel("seconds (median, slowest rank)")
ax.set_title("3D box, 16^3 cells, Q2/Q1")
ax.grid(alpha=0.3, which="both")
ax.legend(fontsize=7, ncol=2)
bx.axhline(5, color="k", lw=0.8, ls="--", label="5% target")
bx.set_xlabel("obstacles")
bx.set_ylabel("(exchange + set + loads) / flow step [%]")
bx.grid(alpha=0.3, which="both")
bx.legend(fontsize=8)
fig.tight_layout()
fig.savefig(sys.argv[2], dpi=120)
