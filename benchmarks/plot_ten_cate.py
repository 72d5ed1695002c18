"""ten Cate et al. (2002) settling sphere: the runs of run_ten_cate.sh
against the measured velocity and gap over time. Writes the error table
(CSV) and a PNG: velocity and gap over time per case, errors against wall
time.
usage: plot_ten_cate.py REFERENCE_DIR RUNS_DIR out.csv out.png"""
import csv
import glob
import os
import sys

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

D = 0.015  # sphere diameter [m]
ref_dir, runs_dir, out_csv, out_png = sys.argv[1:5]


def table(path):
    lines = [l for l in open(path) if not l.startswith("#")]
    rows = list(csv.DictReader(lines))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def rms(a):
    return float(np.sqrt(np.mean(np.square(a))))


runs = []
for d in sorted(glob.glob(os.path.join(runs_dir, "*"))):
    info = os.path.join(d, "run.txt")
    if not os.path.exists(info):
        continue
    case, cpd, zone, dt, seconds = open(info).read().strip().split(",")
    h = table(os.path.join(d, "out", "history.csv"))
    cells = ""
    for line in open(os.path.join(d, "log")):
        if "cells at the end" in line:
            cells = line.split("times, ")[1].split(" cells")[0]
    runs.append(dict(case=case, cpd=float(cpd), zone=float(zone),
                     dt=float(dt), seconds=float(seconds), t=h["time"],
                     v=h["vz"], gap=h["z"] - D / 2, cells=cells))

header = ["case", "cells_per_diameter", "zone_radii", "flow_time_step",
          "cells_at_end", "seconds", "max_velocity", "measured_max_velocity",
          "max_velocity_error", "velocity_rms_error", "gap_rms_error_D"]
rows = []
for r in runs:
    v_ref = table(os.path.join(ref_dir, "ten_cate_%s_velocity.csv" % r["case"]))
    g_ref = table(os.path.join(ref_dir, "ten_cate_%s_height.csv" % r["case"]))
    vmax, vmax_ref = -r["v"].min(), -v_ref["velocity_m_per_s"].min()
    # compared while the sphere is in free fall in the experiment (before
    # its velocity has fallen to half its largest value near the floor)
    t_peak = v_ref["time_s"][np.argmin(v_ref["velocity_m_per_s"])]
    free = (v_ref["time_s"] >= 0) & ((v_ref["time_s"] <= t_peak) |
                                     (-v_ref["velocity_m_per_s"] > 0.5 * vmax_ref))
    v_sim = np.interp(v_ref["time_s"][free], r["t"], r["v"])
    dv = rms(v_sim - v_ref["velocity_m_per_s"][free]) / vmax_ref
    g_ok = (g_ref["time_s"] >= 0) & (g_ref["time_s"] <= r["t"][-1])
    g_sim = np.interp(g_ref["time_s"][g_ok], r["t"], r["gap"])
    dg = rms(g_sim - g_ref["gap_m"][g_ok]) / D
    r.update(v_ref=v_ref, g_ref=g_ref, vmax=vmax, vmax_ref=vmax_ref,
             dvmax=(vmax - vmax_ref) / vmax_ref, dv=dv, dg=dg)
    rows.append([r["case"], r["cpd"], r["zone"], r["dt"], r["cells"],
                 "%.1f" % r["seconds"], "%.5f" % vmax, "%.5f" % vmax_ref,
                 "%.4f" % r["dvmax"], "%.4f" % dv, "%.4f" % dg])
with open(out_csv, "w") as f:
    w = csv.writer(f)
    w.writerow(header)
    w.writerows(rows)
for row in rows:
    print(",".join(str(x) for x in row))

cases = sorted({r["case"] for r in runs})
fig, ax = plt.subplots(3, max(len(cases), 1), figsize=(4.2 * max(len(cases), 1), 11),
                       squeeze=False)
for j, c in enumerate(cases):
    sel = [r for r in runs if r["case"] == c]
    for r in sel:
        label = "%g/D, zone %g R, dt %g s" % (r["cpd"], r["zone"], r["dt"])
        ax[0, j].plot(r["t"], -r["v"], label=label)
        ax[1, j].plot(r["t"], r["gap"] / D, label=label)
    ref = sel[0]
    ax[0, j].plot(ref["v_ref"]["time_s"], -ref["v_ref"]["velocity_m_per_s"],
                  "ko", ms=3, label="experiment")
    ax[1, j].plot(ref["g_ref"]["time_s"], ref["g_ref"]["gap_over_D"], "ko",
                  ms=3, label="experiment")
    ax[0, j].set_title("ten Cate %s" % c)
    ax[0, j].set_ylabel("downward velocity [m/s]")
    ax[1, j].set_ylabel("gap / D")
    for a in ax[:2, j]:
        a.set_xlabel("t [s]")
        a.grid(alpha=0.3)
    ax[0, j].legend(fontsize=7)
    t = [r["seconds"] for r in sel]
    ax[2, j].loglog(t, [abs(r["dvmax"]) for r in sel], "o-", label="|max velocity error|")
    ax[2, j].loglog(t, [r["dv"] for r in sel], "s-", label="velocity rms / max")
    ax[2, j].loglog(t, [r["dg"] for r in sel], "^-", label="gap rms / D")
    ax[2, j].axhline(0.03, color="k", ls="--", lw=0.8)
    ax[2, j].set_xlabel("wall time [s] (one core)")
    ax[2, j].grid(True, which="both", alpha=0.3)
    ax[2, j].legend(fontsize=7)
fig.tight_layout()
fig.savefig(out_png, dpi=110)
