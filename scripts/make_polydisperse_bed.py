#!/usr/bin/env python3
"""Writes a CSV of non-overlapping polydisperse spheres on a jittered cubic
lattice (used by parameter_files/powder_bed_settling.prm).

usage: make_polydisperse_bed.py OUT.csv N R_MIN R_MAX X0 Y0 Z0 X1 Y1 Z1 [SEED]
Radii are uniform in [R_MIN, R_MAX]; the lattice spacing is 2.1 R_MAX and the
jitter keeps every sphere inside its lattice cell, so no two overlap."""
import random
import sys


def main():
    out, n = sys.argv[1], int(sys.argv[2])
    r_min, r_max = float(sys.argv[3]), float(sys.argv[4])
    lo = [float(v) for v in sys.argv[5:8]]
    hi = [float(v) for v in sys.argv[8:11]]
    rng = random.Random(int(sys.argv[11]) if len(sys.argv) > 11 else 1)
    a = 2.1 * r_max
    counts = [int((hi[d] - lo[d]) / a) for d in range(3)]
    if counts[0] * counts[1] * counts[2] < n:
        sys.exit("the box holds only %d lattice sites" % (counts[0] * counts[1] * counts[2]))
    with open(out, "w") as f:
        f.write("x,y,z,radius\n")
        written = 0
        for k in range(counts[2]):
            for j in range(counts[1]):
                for i in range(counts[0]):
                    if written == n:
                        return
                    r = rng.uniform(r_min, r_max)
                    room = 0.5 * a - r
                    c = [lo[0] + (i + 0.5) * a, lo[1] + (j + 0.5) * a, lo[2] + (k + 0.5) * a]
                    x = [c[d] + rng.uniform(-room, room) for d in range(3)]
                    f.write("%.9g,%.9g,%.9g,%.9g\n" % (x[0], x[1], x[2], r))
                    written += 1


if __name__ == "__main__":
    main()
