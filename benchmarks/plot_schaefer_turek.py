"""Error against wall time for Schaefer-Turek 2D-1 (CSV of schaefer_turek_2d1),
with the peer adaflo's published points on this machine.
  /usr/bin/python3 plot_schaefer_turek.py schaefer_turek_2d1.csv out.png"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

rows = [{k: (v if k == "method" else float(v)) for k, v in r.items()}
        for r in csv.DictReader(open(sys.argv[1]))]
fig, ax = plt.subplots(figsize=(6.5, 4.5))
styles = {("newton", 2): ("tab:blue", "o"), ("newton", 3): ("tab:green", "s"),
          ("bdf2", 2): ("tab:red", "o"), ("bdf2", 3): ("tab:orange", "s")}
for (method, degree), (colour, marker) in styles.items():
    sel = [r for r in rows if r["method"] == method and r["degree"] == degree]
    if not sel:
        continue
    t = [r["seconds"] for r in sel]
    ax.loglog(t, [r["largest_error"] for r in sel], marker + "-", color=colour,
              label=f"MeltDEM Q{degree}/Q{degree - 1} {method}, largest error")
    ax.loglog(t, [r["error_c_D"] for r in sel], ".--", color=colour, alpha=0.5,
              label=f"MeltDEM Q{degree}/Q{degree - 1} {method}, c_D")
ax.loglog([3.9, 21, 176], [8e-3, 2e-3, 5e-4], "ks-", label="adaflo, largest error (peer)")
ax.set_xlabel("wall time, one core [s]")
ax.set_ylabel("relative error against the fine-grid reference")
ax.set_title("Schaefer-Turek 2D-1, refinements %d-%d of channel_with_cylinder"
             % (min(r["refinement"] for r in rows), max(r["refinement"] for r in rows)))
ax.grid(alpha=0.3, which="both")
ax.legend(fontsize=8)
fig.tight_layout()
fig.savefig(sys.argv[2], dpi=120)
