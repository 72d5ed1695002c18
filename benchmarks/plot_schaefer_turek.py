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
for method, colour in [("picard", "tab:blue"), ("bdf2", "tab:red")]:
    sel = [r for r in rows if r["method"] == method]
    if not sel:
        continue
    t = [r["seconds"] for r in sel]
    ax.loglog(t, [r["largest_error"] for r in sel], "o-", color=colour,
              label=f"MeltDEM {method}, largest error")
    ax.loglog(t, [r["error_c_D"] for r in sel], ".--", color=colour, alpha=0.6,
              label=f"MeltDEM {method}, c_D")
ax.loglog([3.9, 21, 176], [8e-3, 2e-3, 5e-4], "ks-", label="adaflo, largest error (peer)")
ax.set_xlabel("wall time, one core [s]")
ax.set_ylabel("relative error against the fine-grid reference")
ax.set_title("Schaefer-Turek 2D-1, Q2/Q1, refinements %d-%d" % (rows[0]["refinement"], rows[-1]["refinement"]))
ax.grid(alpha=0.3, which="both")
ax.legend(fontsize=8)
fig.tight_layout()
fig.savefig(sys.argv[2], dpi=120)
