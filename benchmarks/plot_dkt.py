"""Drafting, kissing and tumbling of two disks (parameter_files/
coupled_dkt_2d.prm): the runs of run_dkt.sh against the curves of Uhlmann
(2005) and Koblitz et al. (2017) (benchmarks/reference/dkt_uhlmann2005/).
Writes a table (CSV) of each run's peak velocities, their times and the
kissing time beside the reference curves' own, and a PNG of position,
velocity, lateral position and angular velocity over time.
usage: plot_dkt.py REFERENCE_DIR RUNS_DIR out.csv out.png"""
import csv
import glob
import os
import sys

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

d = 0.0025  # disk diameter [m]
length = 0.06  # channel length [m]; the upstream end at y = length
width = 0.02  # channel width [m]
u_ref = np.sqrt(np.pi * d / 2 * 0.5 * 9.81)  # [m/s]
t_ref = d / u_ref  # [s]
ref_dir, runs_dir, out_csv, out_png = sys.argv[1:5]
disks = ("trailing", "leading")  # particle ids 0 and 1


def curve(name):
    a = np.loadtxt(os.path.join(ref_dir, name))
    return a[np.argsort(a[:, 0])]


# the reference curves in SI, the frame of the scene: time [s], position
# along gravity from the upstream end [m], downward velocity [m/s], lateral
# offset from the centre line [m], angular velocity [1/s]
refs = {}
for disk in disks:
    u = {q: curve("Uhlmann2005-%s-%s-particle.csv" % (f, disk))
         for q, f in (("s", "fig6a"), ("v", "fig6b"), ("lat", "fig7a"),
                      ("w", "fig8"))}
    k = {q: curve("Koblitz2017-%s-%s-particle.csv" % (f, disk))
         for q, f in (("s", "fig10c"), ("v", "fig10d"), ("lat", "fig10a"),
                      ("w", "fig10e"))}
    refs[("Uhlmann 2005", disk)] = dict(
        s=(u["s"][:, 0], u["s"][:, 1] / 100),
        v=(u["v"][:, 0], u["v"][:, 1] / 100),
        lat=(u["lat"][:, 0], u["lat"][:, 1] / 100),
        w=(u["w"][:, 0], u["w"][:, 1]))
    refs[("Koblitz et al. 2017", disk)] = dict(
        s=(k["s"][:, 0] * t_ref, -k["s"][:, 1] * d),
        v=(k["v"][:, 0] * t_ref, -k["v"][:, 1] * u_ref),
        lat=(k["lat"][:, 0] * t_ref, (k["lat"][:, 1] - 4) * d),
        w=(k["w"][:, 0] * t_ref, k["w"][:, 1] / t_ref))


def overtaking_time(t, s_trailing, s_leading):
    """The first time the trailing disk passes the leading one along
    gravity (the tumbling), linearly interpolated; nan if it does not."""
    ahead = s_trailing - s_leading
    i = np.nonzero((ahead[1:] > 0) & (ahead[:-1] <= 0))[0]
    if not len(i):
        return float("nan")
    k = i[0]
    return float(t[k] - ahead[k] * (t[k + 1] - t[k]) / (ahead[k + 1] - ahead[k]))


t_end = 0.29  # [s] lateral offsets compared here (the references end at 0.3)
uhl = {disk: refs[("Uhlmann 2005", disk)] for disk in disks}
tu = np.linspace(0.01, 0.295, 2000)
uhlmann_overtake = overtaking_time(
    tu, *[np.interp(tu, *uhl[disk]["s"]) for disk in disks])
uhlmann_lat_end = {disk: float(np.interp(t_end, *uhl[disk]["lat"]))
                   for disk in disks}


def peak(t, v):
    i = int(np.argmax(v))
    return float(v[i]), float(t[i])


runs = []
for r in sorted(glob.glob(os.path.join(runs_dir, "*"))):
    info = os.path.join(r, "run.txt")
    if not os.path.exists(info):
        continue
    fields = open(info).read().strip().split(",")
    cpd, zone, dt, seconds = fields[:4]
    # the repulsion's range [cells] and strength [buoyant weights]; runs
    # without these fields had none
    repulsion = (float(fields[4]), float(fields[5])) if len(fields) > 5 \
        else (0.0, 0.0)
    rows = list(csv.DictReader(open(os.path.join(r, "out", "history.csv"))))
    # the mesh reaches at least the cells per diameter asked for (whole
    # levels): the log gives what it reached
    reached = float(cpd)
    log = os.path.join(r, "log")
    if os.path.exists(log):
        for line in open(log):
            if "cells per diameter of the smallest particle" in line:
                reached = float(line.split("), ")[1].split(" cells")[0])
    run = dict(cpd=float(cpd), reached=reached, zone=float(zone),
               dt=float(dt), seconds=float(seconds), repulsion=repulsion)
    for i, disk in enumerate(disks):
        sel = [x for x in rows if int(x["id"]) == i]
        t = np.array([float(x["time"]) for x in sel])
        run[disk] = dict(
            t=t,
            s=length - np.array([float(x["y"]) for x in sel]),
            v=-np.array([float(x["vy"]) for x in sel]),
            lat=np.array([float(x["x"]) for x in sel]) - width / 2,
            w=np.array([float(x["w"]) for x in sel]),
            x=np.array([float(x["x"]) for x in sel]),
            y=np.array([float(x["y"]) for x in sel]))
    a, b = run["trailing"], run["leading"]
    n = min(len(a["t"]), len(b["t"]))
    gap = np.hypot(a["x"][:n] - b["x"][:n], a["y"][:n] - b["y"][:n]) - d
    # kissing: the gap first closes below 2% of the diameter (a repulsion
    # keeps it wider); the first closest approach: the first local minimum
    # of the gap once it is below half a diameter
    close = np.nonzero(gap < 0.02 * d)[0]
    run["kiss"] = float(a["t"][close[0]]) if len(close) else float("nan")
    near = np.nonzero((gap[1:-1] < 0.5 * d) & (gap[1:-1] <= gap[:-2]) &
                      (gap[1:-1] < gap[2:]))[0]
    run["approach"] = float(a["t"][near[0] + 1]) if len(near) else \
        float("nan")
    run["approach_gap"] = float(gap[near[0] + 1] / d) if len(near) else \
        float("nan")
    run["least_gap"] = float(gap.min() / d)
    run["overtake"] = overtaking_time(a["t"][:n], a["s"][:n], b["s"][:n])
    for disk in disks:
        run["lat_end_" + disk] = float(np.interp(t_end, run[disk]["t"],
                                                 run[disk]["lat"]))
    runs.append(run)

header = ["cells_per_diameter", "cells_per_diameter_reached", "zone_radii",
          "flow_time_step", "repulsion_range_cells",
          "repulsion_strength_weights", "seconds",
          "trailing_peak_velocity", "trailing_peak_time",
          "leading_peak_velocity", "leading_peak_time", "kissing_time",
          "closest_approach_time", "closest_approach_gap_over_d",
          "least_gap_over_d", "uhlmann_trailing_peak_velocity",
          "uhlmann_trailing_peak_time", "uhlmann_leading_peak_velocity",
          "uhlmann_leading_peak_time", "koblitz_trailing_peak_velocity",
          "koblitz_trailing_peak_time", "trailing_peak_error_vs_uhlmann",
          "trailing_peak_error_vs_koblitz", "overtaking_time",
          "uhlmann_overtaking_time", "trailing_lateral_at_0.29_over_d",
          "leading_lateral_at_0.29_over_d",
          "uhlmann_trailing_lateral_at_0.29_over_d",
          "uhlmann_leading_lateral_at_0.29_over_d"]
ut = peak(*refs[("Uhlmann 2005", "trailing")]["v"])
ul = peak(*refs[("Uhlmann 2005", "leading")]["v"])
kt = peak(*refs[("Koblitz et al. 2017", "trailing")]["v"])
rows = []
for run in runs:
    # the drafting peak: before the first closest approach (after it a
    # repulsion may throw the disks apart and together again)
    tt = run["trailing"]["t"]
    before = tt <= (run["approach"] if np.isfinite(run["approach"]) else
                    tt[-1])
    pt = peak(tt[before], run["trailing"]["v"][before])
    pl = peak(run["leading"]["t"], run["leading"]["v"])
    rows.append(["%g" % run["cpd"], "%g" % run["reached"], "%g" % run["zone"],
                 "%g" % run["dt"], "%g" % run["repulsion"][0],
                 "%g" % run["repulsion"][1], "%.1f" % run["seconds"], "%.5f" % pt[0], "%.4f" % pt[1],
                 "%.5f" % pl[0], "%.4f" % pl[1], "%.4f" % run["kiss"],
                 "%.4f" % run["approach"], "%.4f" % run["approach_gap"],
                 "%.4f" % run["least_gap"], "%.5f" % ut[0], "%.4f" % ut[1],
                 "%.5f" % ul[0], "%.4f" % ul[1], "%.5f" % kt[0],
                 "%.4f" % kt[1], "%.4f" % (pt[0] / ut[0] - 1),
                 "%.4f" % (pt[0] / kt[0] - 1), "%.4f" % run["overtake"],
                 "%.4f" % uhlmann_overtake,
                 "%.3f" % (run["lat_end_trailing"] / d),
                 "%.3f" % (run["lat_end_leading"] / d),
                 "%.3f" % (uhlmann_lat_end["trailing"] / d),
                 "%.3f" % (uhlmann_lat_end["leading"] / d)])
with open(out_csv, "w") as f:
    w = csv.writer(f)
    w.writerow(header)
    w.writerows(rows)
for row in [header] + rows:
    print(",".join(row))

quantities = (("s", "position along gravity / d", 1 / d),
              ("v", "downward velocity / u_ref", 1 / u_ref),
              ("lat", "lateral offset / d", 1 / d),
              ("w", "angular velocity * t_ref", t_ref))
fig, ax = plt.subplots(2, 2, figsize=(11, 8))
styles = {"trailing": "-", "leading": "--"}
for a, (q, label, scale) in zip(ax.flat, quantities):
    for (source, disk), ref in refs.items():
        marker = "o" if source.startswith("Uhlmann") else "s"
        a.plot(ref[q][0] / t_ref, ref[q][1] * scale, marker, ms=2.5,
               mfc="none", color="k" if disk == "trailing" else "0.55",
               label="%s, %s" % (source, disk))
    for run in runs:
        for disk in disks:
            r = run[disk]
            a.plot(r["t"] / t_ref, r[q] * scale, styles[disk],
                   label="MeltDEM %g/d, dt %g s, repulsion %g x %g, %s"
                   % (run["reached"], run["dt"], *run["repulsion"], disk))
    a.set_xlabel("t / t_ref")
    a.set_ylabel(label)
    a.grid(alpha=0.3)
ax[0, 1].legend(fontsize=6)
fig.suptitle("Drafting, kissing, tumbling: two disks, density ratio 1.5, "
             "Re_ref = %.0f" % (u_ref * d / 1e-6))
fig.tight_layout()
fig.savefig(out_png, dpi=110)
