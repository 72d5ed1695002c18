"""L1 shape error and area change against wall time for the level-set
advection cases (CSV of run_level_set_advection.sh), with the observed orders.
  /usr/bin/python3 plot_level_set_advection.py level_set_advection.csv out.png"""
import csv
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

rows = list(csv.DictReader(open(sys.argv[1])))
fig, axes = plt.subplots(1, 2, figsize=(11, 4.5))
for case, ax in zip(["single_vortex", "zalesak"], axes):
    for reinit, style in [("0", "o--"), ("1", "s-")]:
        sel = sorted((r for r in rows if r["case"] == case and r["reinitialization_steps"] == reinit),
                     key=lambda r: int(r["refinement"]))
        if not sel:
            continue
        t = [float(r["seconds"]) for r in sel]
        e = [max(float(r["relative_l1_shape_error"]), 1e-6) for r in sel]
        v = [max(abs(float(r["relative_volume_change"])), 1e-14) for r in sel]
        # a zero error (the sampled phases agree everywhere) is drawn at 1e-6
        # and gives no order
        raw = [float(r["relative_l1_shape_error"]) for r in sel]
        orders = ["%.2f" % math.log2(raw[k - 1] / raw[k]) if raw[k - 1] > 0 and raw[k] > 0 else "-"
                  for k in range(1, len(raw))]
        label = "reinit %s step%s" % (reinit, "" if reinit == "1" else "s")
        ax.loglog(t, e, style, label=f"L1 shape error, {label} (orders {', '.join(orders)})")
        ax.loglog(t, v, style, alpha=0.5, label=f"|area change|, {label}")
        for r, x, y in zip(sel, t, e):
            ax.annotate(f"{r['cells']} cells", (x, y), fontsize=7, textcoords="offset points", xytext=(4, 4))
    ax.set_title({"single_vortex": "single vortex, T = 8 (time reversed)",
                  "zalesak": "Zalesak slotted disk, one rotation"}[case])
    ax.set_xlabel("wall time, one core [s]")
    ax.set_ylabel("relative to the initial shape")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7)
fig.suptitle("Conservative level set, Q2, SSP-RK3, Courant 0.2")
fig.tight_layout()
fig.savefig(sys.argv[2], dpi=120)
