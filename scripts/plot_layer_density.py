#!/usr/bin/python3
"""Plot the layer relative density and the cumulative density of a
multi-layer spreading run (layer_density.csv of a MeltDEM run with
'Layer density/enabled = true') against the layer number, with the measured
layers of Gaboriault et al. (benchmarks/reference/gaboriault_layer_density.csv).
usage: plot_layer_density.py layer_density.csv layer_density.png [label]"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

here = os.path.dirname(os.path.abspath(__file__))
reference = os.path.join(here, "..", "benchmarks", "reference",
                         "gaboriault_layer_density.csv")


def rows_of(path):
    with open(path) as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


rows = [r for r in rows_of(sys.argv[1]) if int(float(r["layer"])) > 0]
label = sys.argv[3] if len(sys.argv) > 3 else "MeltDEM"
layers = [int(float(r["layer"])) for r in rows]
fig, axes = plt.subplots(2, 1, figsize=(7, 6.5), sharex=True)
if os.path.exists(reference):
    ref = rows_of(reference)
    k = [int(r["layer"]) for r in ref]
    mean = [float(r["mean"]) for r in ref]
    std = [float(r["std"]) for r in ref]
    axes[0].errorbar(k, mean, yerr=std, fmt="s", color="k", ms=4, capsize=2,
                     label="experiment (Gaboriault et al.)")
    # the study's cumulative density leaves out the first layer
    cum = [sum(mean[1:i + 1]) / i for i in range(1, len(mean))]
    axes[1].plot(k[1:], cum, "s", color="k", ms=4,
                 label="experiment, layers 2..k")
    axes[0].set_xlim(0, max(k) + 1)
axes[0].plot(layers, [float(r["layer_relative_density"]) for r in rows],
             "-o", ms=4, label=label)
axes[0].set_ylabel("layer relative density")
# cumulative density as the study defines it: layers 2..k, (V_k - V_1) /
# ((k - 1) thickness area), the mean of LRD_2 .. LRD_k
lrd = [float(r["layer_relative_density"]) for r in rows]
if len(lrd) > 1:
    axes[1].plot(layers[1:], [sum(lrd[1:i + 1]) / i for i in range(1, len(lrd))],
                 "-o", ms=4, label=label + ", layers 2..k")
axes[1].set_ylabel("cumulative density (layers 2..k)")
axes[1].set_xlabel("layer")
for a in axes:
    a.grid(True, alpha=0.3)
    a.legend(fontsize=8)
fig.tight_layout()
fig.savefig(sys.argv[2], dpi=110)
