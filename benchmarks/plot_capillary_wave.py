"""Standing waves: the errors against wall time (left; capillary wave: the RMS
error of the amplitude against Prosperetti's solution, both cases: the
period's and the damping rate's errors) and the amplitude of every run
against linear theory (right).
usage: plot_capillary_wave.py CASE summary.csv RUNS_DIR out.png"""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from capillary_wave_measures import CAPILLARY, MELT_POOL  # noqa: E402
from capillary_wave_theory import normal_mode, prosperetti_amplitude  # noqa: E402

case, summary, runs, png = sys.argv[1:5]
rows = list(csv.DictReader(open(summary)))
fig, ax = plt.subplots(1, 2, figsize=(13, 4.8))
families = [("uniform", "o-", [r for r in rows if int(r["interface_levels"]) == 0]),
            ("refined at the interface", "s--",
             [r for r in rows if int(r["interface_levels"]) > 0])]
keys = [("period_error", "period"), ("damping_error", "damping rate")]
if case == "capillary":
    keys.insert(0, ("rms_error", "RMS amplitude error / a0"))
for name, style, family in families:
    if not family:
        continue
    family.sort(key=lambda r: float(r["seconds"]))
    seconds = [float(r["seconds"]) for r in family]
    for k, (key, label) in enumerate(keys):
        ax[0].loglog(seconds, [abs(float(r[key])) for r in family], style,
                     color="C%d" % k, label="%s, %s" % (label, name))
    for r, x in zip(family, seconds):
        ax[0].annotate("%s (%s cells)" % (r["mesh"], r["cells"]),
                       (x, abs(float(r[keys[0][0]]))), fontsize=7)
ax[0].axhline(0.1, color="k", ls=":", lw=0.8)
ax[0].set_xlabel("wall time [s] (one core)")
ax[0].set_ylabel("|relative error| (dotted: 10%)")
ax[0].legend(fontsize=7)
ax[0].grid(True, which="both", alpha=0.3)
end = 0.0
a0 = None
for r in rows:
    data = list(csv.DictReader(open(os.path.join(runs, "statistics_%s.csv" % r["mesh"]))))
    t = np.array([float(d["time"]) for d in data])
    a = np.array([float(d["wave_amplitude"]) for d in data])
    a0 = a[0]
    end = max(end, t[-1])
    ax[1].plot(t, a / a0, lw=1, label="%s (%s cells)" % (r["mesh"], r["cells"]))
fine = np.linspace(0, end, 4001)
if case == "capillary":
    p = CAPILLARY
    ax[1].plot(fine, prosperetti_amplitude(fine, p["k"], p["rho1"], p["rho2"], p["nu"],
                                           p["sigma"], p["g"], 1.0),
               "k", lw=1.5, label="Prosperetti (1981)")
    ax[1].set_title("capillary wave, La = 3000, a0 = 0.01 lambda")
else:
    omega, damping = normal_mode(**MELT_POOL)
    ax[1].plot(fine, np.exp(-damping * fine) * np.cos(omega * fine), "k",
               lw=1.5, label="viscous normal mode exp(-gamma t) cos(omega t)")
    ax[1].plot(fine, np.exp(-damping * fine), "k:", lw=1,
               label="envelope of the viscous normal mode (%.4g ms, %.4g 1/s)"
               % (2e3 * math.pi / omega, damping))
    ax[1].plot(fine, -np.exp(-damping * fine), "k:", lw=1)
    ax[1].set_title("melt pool wave, a0 = %.3g um" % (1e6 * a0))
ax[1].set_xlabel("t [s]")
ax[1].set_ylabel("amplitude of the cosine mode / a0")
ax[1].legend(fontsize=7)
ax[1].grid(True, alpha=0.3)
fig.tight_layout()
fig.savefig(png, dpi=120)
