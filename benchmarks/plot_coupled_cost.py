#!/usr/bin/env python3
"""Stacked cost split of a coupled step against the number of particles, one
bar group per rank count (benchmarks/run_coupled_cost.sh).

usage: plot_coupled_cost.py coupled_cost.csv coupled_cost.png
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

rows = list(csv.DictReader(open(sys.argv[1])))
parts = [("flow_solve_s", "flow solve"), ("load_integrals_s", "load integrals"),
         ("exchange_s", "exchange"), ("dem_substeps_s", "DEM sub-steps"),
         ("output_s", "output")]
fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 4.2))
labels = [f"{r['particles']} / {r['ranks']}r" for r in rows]
bottom = [0.0] * len(rows)
for key, name in parts:
    per_step = [float(r[key]) / float(r["flow_steps"]) for r in rows]
    ax.bar(labels, per_step, bottom=bottom, label=name)
    bottom = [b + v for b, v in zip(bottom, per_step)]
ax.set_yscale("log")
ax.set_ylabel("wall time per flow step [s]")
ax.set_xlabel("particles / ranks")
ax.legend(fontsize=8)
for ranks, marker in (("1", "o"), ("2", "s")):
    sel = [r for r in rows if r["ranks"] == ranks]
    bx.loglog([int(r["particles"]) for r in sel],
              [float(r["exchange_plus_dem_over_flow_solve"]) for r in sel],
              marker=marker, label=f"{ranks} rank(s)")
bx.axhline(0.2, color="k", ls="--", lw=0.8, label="target 0.2")
bx.set_xlabel("particles")
bx.set_ylabel("(exchange + DEM sub-steps) / flow solve")
bx.legend(fontsize=8)
fig.tight_layout()
fig.savefig(sys.argv[2], dpi=120)
