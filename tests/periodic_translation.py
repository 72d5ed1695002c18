"""Periodic faces in a coupled run, through the application: a particle
settling beside a periodic face is its own translate.
- 2D (tests/app/periodic_disk_2d.prm, periodic in x): a disk (R = 0.1 m) at
  x = 0.53 m and at x = 0.03 m, where it spans the periodic face, half a box
  apart, on the uniform mesh and on a mesh that follows the disk ('cells per
  diameter', so that the refined band also crosses the face).
- 3D (tests/app/periodic_sphere_3d.prm, periodic in x and y): a sphere
  (R = 0.2 m) at (0.55, 0.5, 0.55) and at (0.05, 0, 0.55), where it spans
  both periodic directions and their edge (three images), on the uniform
  mesh.
The shifts are whole numbers of coarse cells, so each pair of meshes are
translates too, and the periodic box makes the two runs of a pair the same
motion up to the solver: the test requires the position (relative to the
start, across the wrap), velocity, spin and hydrodynamic force to agree to
1e-7 of their scales (the fall 0.05 s x the velocity, the weight) after
every flow step. Before the obstacles had periodic images the 2D disk
spanning the face lost the part of its mask beyond it (its velocity 13% off
after 0.05 s), and refinement across the face stopped the run.
usage: periodic_translation.py MELTDEM PRM WORKDIR [MPIEXEC NPROC]"""
import csv
import math
import os
import re
import shutil
import subprocess
import sys

meltdem, prm, workdir = [os.path.abspath(a) for a in sys.argv[1:4]]
launcher = [sys.argv[4], "-np", sys.argv[5]] if len(sys.argv) > 5 else []
shutil.rmtree(workdir, ignore_errors=True)
os.makedirs(workdir)
text = open(prm).read()
dim = 3 if re.search(r"set dimension *= *3", text) else 2
csv_name = re.search(r"set file *= *(\S+)", text).group(1)
axes = "xyz"[:dim]
g, rho_s = 9.81, 2000.0
if dim == 2:
    radius, depth = 0.1, 0.2
    inside, across = (0.53, 0.5), (0.03, 0.5)
    weight = rho_s * math.pi * radius**2 * depth * g
    meshes = (False, True)
    spins = ["w"]
else:
    radius = 0.2
    inside, across = (0.55, 0.5, 0.55), (0.05, 0.0, 0.55)
    weight = rho_s * 4 / 3 * math.pi * radius**3 * g
    meshes = (False,)
    spins = ["wx", "wy", "wz"]


def run(name, centre, adaptive):
    d = os.path.join(workdir, name)
    os.makedirs(d)
    t = text
    if adaptive:
        t = t.replace("  set refinements    = 2\n",
                      "  set refinements    = 1\n"
                      "  set cells per diameter = 6\n")
    open(os.path.join(d, "run.prm"), "w").write(t)
    open(os.path.join(d, csv_name), "w").write(
        "%s,radius\n%s,%.17g\n" % (",".join(axes),
                                   ",".join("%.17g" % c for c in centre),
                                   radius))
    done = subprocess.run(launcher + [meltdem, "run.prm"], cwd=d,
                          capture_output=True, text=True)
    if done.returncode != 0:
        sys.exit("%s: exit %d\n%s" % (name, done.returncode,
                                      done.stdout + done.stderr))
    cells = re.search(r"flow mesh: ([0-9]+) cells", done.stdout)
    rows = list(csv.DictReader(open(os.path.join(d, "out",
                                                 "history.csv"))))
    return rows, cells.group(1) if cells else "?"


def norm(ra, rb, columns):
    return math.sqrt(sum((float(ra[c]) - float(rb[c]))**2 for c in columns))


failures = []
vertical = "v" + axes[-1]
for adaptive in meshes:
    kind = "adaptive" if adaptive else "uniform"
    a, cells_a = run(kind + "_inside", inside, adaptive)
    b, cells_b = run(kind + "_across", across, adaptive)
    if len(a) != len(b) or len(a) < 10:
        failures.append("%s: %d and %d history rows" % (kind, len(a), len(b)))
        continue
    v_scale = max(abs(float(r[vertical])) for r in a)
    worst = {"position": 0, "velocity": 0, "spin": 0, "force": 0}
    for ra, rb in zip(a, b):
        moved = 0
        for k, x in enumerate(axes):
            dx = (float(ra[x]) - inside[k]) - (float(rb[x]) - across[k])
            moved += (dx - round(dx))**2  # the periodic wrap (unit box)
        worst["position"] = max(worst["position"],
                                math.sqrt(moved) / (0.05 * v_scale))
        worst["velocity"] = max(worst["velocity"],
                                norm(ra, rb, ["v" + x for x in axes]) /
                                v_scale)
        worst["spin"] = max(worst["spin"],
                            norm(ra, rb, spins) * radius / v_scale)
        worst["force"] = max(worst["force"],
                             norm(ra, rb, ["f" + x for x in axes]) / weight)
    print("%dD, %s mesh (%s and %s cells): largest differences %s; final "
          "velocity %.6f m/s, force %.4f N"
          % (dim, kind, cells_a, cells_b,
             ", ".join("%s %.1e" % kv for kv in worst.items()),
             float(a[-1][vertical]), float(a[-1]["f" + axes[-1]])))
    for what, value in worst.items():
        if not value < 1e-7:
            failures.append("%s mesh: %s differs by %.2e" % (kind, what,
                                                            value))
if failures:
    sys.exit("\n".join(failures))
