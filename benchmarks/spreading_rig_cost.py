#!/usr/bin/python3
"""Cost of each layer of a spreading-rig run: particles, DEM steps and wall
time between consecutive layer measures, from the run's log (the progress
lines 'step N | t = T s | ... | elapsed W'), its layer_density.csv and its
statistics.csv (particles in the scene). Prints CSV:

  layer,t_end,particles_mean,particles_max,steps,wall_seconds,particle_steps_per_second

Layer 0 is the base layer (from t = 0). The wall time at a measure is
interpolated linearly in the step number between the progress lines around
it (they come every 'Output/progress interval' of wall time).
usage: spreading_rig_cost.py LOG layer_density.csv statistics.csv [RANKS]"""
import bisect
import csv
import re
import sys

if len(sys.argv) < 4:
    sys.exit(__doc__)
log, layers_csv, statistics_csv = sys.argv[1:4]
ranks = sys.argv[4] if len(sys.argv) > 4 else ""


def rows_of(path):
    with open(path) as f:
        return list(csv.DictReader(l for l in f if not l.startswith("#")))


units = {"s": 1.0, "min": 60.0, "h": 3600.0}
progress = []  # (step, t, wall seconds)
pattern = re.compile(r"step\s+(\d+) \| t = (\S+) s \|.*\| elapsed ([\d.e+]+) (s|min|h)")
with open(log, errors="replace") as f:
    for line in f:
        m = pattern.search(line)
        if m:
            progress.append((int(m.group(1)), float(m.group(2)),
                             float(m.group(3)) * units[m.group(4)]))
if len(progress) < 2:
    sys.exit(f"{log}: fewer than two progress lines")
progress.insert(0, (0, 0.0, 0.0))
times = [p[1] for p in progress]


def at(t):
    """Step and wall time at simulated time t (linear between the lines)."""
    i = min(max(bisect.bisect_left(times, t), 1), len(progress) - 1)
    (s0, t0, w0), (s1, t1, w1) = progress[i - 1], progress[i]
    f = 0.0 if t1 == t0 else (t - t0) / (t1 - t0)
    return s0 + f * (s1 - s0), w0 + f * (w1 - w0)


stats = [(float(r["time"]), int(float(r["particles"]))) for r in rows_of(statistics_csv)]
print("layer,t_end,particles_mean,particles_max,steps,wall_seconds,"
      "particle_steps_per_second" + (",ranks" if ranks else ""))
t_prev = 0.0
for r in rows_of(layers_csv):
    t = float(r["time"])
    if t > times[-1]:
        break
    n = [p for (ts, p) in stats if t_prev <= ts <= t] or [0]
    s0, w0 = at(t_prev)
    s1, w1 = at(t)
    steps, wall = s1 - s0, w1 - w0
    mean = sum(n) / len(n)
    rate = mean * steps / wall if wall > 0 else float("nan")
    print(f"{int(float(r['layer']))},{t:.6g},{mean:.0f},{max(n)},{steps:.0f},"
          f"{wall:.1f},{rate:.4g}" + (f",{ranks}" if ranks else ""))
    t_prev = t
