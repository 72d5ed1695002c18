"""Periodic faces in a coupled run, through the application: a disk settling
beside a periodic face (tests/app/periodic_disk_2d.prm, periodic in x) is
its own translate. The script runs the scene with the disk at x = 0.53 m
and at x = 0.03 m, where it spans the periodic face (its radius is 0.1 m),
half a box apart, on the uniform mesh and on a mesh that follows the disk
('cells per diameter', so that the refined band also crosses the face);
the shift is a whole number of coarse cells, so each pair of meshes are
translates too. The periodic box makes the two runs of a pair the same
motion up to the solver: the test requires the disk's position (relative
to its start), velocity, spin and hydrodynamic force to agree to 1e-7 of
their scales (the fall 0.05 s x the velocity, the weight) after every flow
step. Before the obstacles had periodic images the disk spanning the face
lost the part of its mask beyond it (the force changed by tens of percent),
and refinement across the face stopped the run.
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


def run(name, x0, adaptive):
    d = os.path.join(workdir, name)
    os.makedirs(d)
    t = text
    if adaptive:
        t = t.replace("  set refinements    = 2\n",
                      "  set refinements    = 1\n"
                      "  set cells per diameter = 6\n")
    open(os.path.join(d, "run.prm"), "w").write(t)
    open(os.path.join(d, "periodic_disk_2d.csv"), "w").write(
        "x,y,radius\n%.17g,0.5,0.1\n" % x0)
    done = subprocess.run(launcher + [meltdem, "run.prm"], cwd=d,
                          capture_output=True, text=True)
    if done.returncode != 0:
        sys.exit("%s: exit %d\n%s" % (name, done.returncode,
                                      done.stdout + done.stderr))
    cells = re.search(r"flow mesh: ([0-9]+) cells", done.stdout)
    rows = list(csv.DictReader(open(os.path.join(d, "out",
                                                 "history.csv"))))
    return rows, cells.group(1) if cells else "?"


failures = []
rho_s, radius, depth, g = 2000.0, 0.1, 0.2, 9.81
weight = rho_s * math.pi * radius**2 * depth * g
for adaptive in (False, True):
    kind = "adaptive" if adaptive else "uniform"
    a, cells_a = run(kind + "_inside", 0.53, adaptive)
    b, cells_b = run(kind + "_across", 0.03, adaptive)
    if len(a) != len(b) or len(a) < 10:
        failures.append("%s: %d and %d history rows" % (kind, len(a), len(b)))
        continue
    v_scale = max(abs(float(r["vy"])) for r in a)
    worst = {"position": 0, "velocity": 0, "spin": 0, "force": 0}
    for ra, rb in zip(a, b):
        dx = (float(ra["x"]) - 0.53) - (float(rb["x"]) - 0.03)
        dx -= round(dx)  # the periodic wrap
        dy = float(ra["y"]) - float(rb["y"])
        worst["position"] = max(worst["position"],
                                math.hypot(dx, dy) / (0.05 * v_scale))
        worst["velocity"] = max(worst["velocity"], math.hypot(
            float(ra["vx"]) - float(rb["vx"]),
            float(ra["vy"]) - float(rb["vy"])) / v_scale)
        worst["spin"] = max(worst["spin"], abs(float(ra["w"]) -
                                               float(rb["w"])) *
                            radius / v_scale)
        worst["force"] = max(worst["force"], math.hypot(
            float(ra["fx"]) - float(rb["fx"]),
            float(ra["fy"]) - float(rb["fy"])) / weight)
    print("%s mesh (%s and %s cells): largest differences %s; final "
          "velocity %.6f m/s, force %.4f N"
          % (kind, cells_a, cells_b,
             ", ".join("%s %.1e" % kv for kv in worst.items()),
             float(a[-1]["vy"]), float(a[-1]["fy"])))
    for what, value in worst.items():
        if not value < 1e-7:
            failures.append("%s mesh: %s differs by %.2e" % (kind, what,
                                                            value))
if failures:
    sys.exit("\n".join(failures))
