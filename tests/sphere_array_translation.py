"""A periodic array of spheres is the same wherever its sphere sits in the
periodic cell, through the application (the flow scene of
parameter_files/flow_sphere_array.prm: one sphere of radius 0.2 in a unit
box periodic in x, y and z, driven by a body force along x, steady Stokes,
8^3 cells). The test moves the sphere by whole cells: from (0.3, 0.3, 0.3)
to (0.425, 0.425, 0.425) and to (0.05, 0.05, 0.05), where it spans all
three pairs of periodic faces and their edges and corner (7 periodic images).
The mean velocity must agree to 1e-7 on these meshes, which are translates
of each other. Before, the sphere beyond a face lost its part there (+26%
kinetic energy at a corner), and at (0.3, 0.3, 0.3) the solver stopped with
NaN (a singular multigrid level). With one level of refinement around the
sphere (so that the refined band crosses the faces, the meshes then differ
by the refinement that keeps both sides of a periodic face alike) the mean
velocity must agree within 1e-3.
usage: sphere_array_translation.py MELTDEM PRM WORKDIR"""
import csv
import os
import re
import shutil
import subprocess
import sys

meltdem, prm, workdir = [os.path.abspath(a) for a in sys.argv[1:4]]
shutil.rmtree(workdir, ignore_errors=True)
os.makedirs(workdir)
text = open(prm).read()
text = text.replace("set refinements         = 4", "set refinements = 3")
text = re.sub(r"set directory *= *\S+", "set directory = out", text)
text = re.sub(r"\n# .*", "", text)


def mean_velocity(name, centre, obstacle_levels):
    d = os.path.join(workdir, name)
    os.makedirs(d)
    t = text.replace("set centres = 0.5, 0.5, 0.5",
                     "set centres = %s\n    set refinements = %d"
                     % (centre, obstacle_levels))
    if obstacle_levels:
        t = t.replace("set refinements = 3", "set refinements = 2")
    open(os.path.join(d, "run.prm"), "w").write(t)
    done = subprocess.run([meltdem, "run.prm"], cwd=d, capture_output=True,
                          text=True)
    if done.returncode != 0:
        sys.exit("%s: exit %d\n%s" % (name, done.returncode,
                                      done.stdout + done.stderr))
    rows = list(csv.DictReader(open(os.path.join(d, "out",
                                                 "statistics.csv"))))
    return float(rows[-1]["mean_ux"])


failures = []
centres = ["0.3, 0.3, 0.3", "0.425, 0.425, 0.425", "0.05, 0.05, 0.05"]
for levels, tolerance in ((0, 1e-7), (1, 1e-3)):
    u = [mean_velocity("levels%d_%d" % (levels, k), c, levels)
         for k, c in enumerate(centres)]
    spread = (max(u) - min(u)) / abs(u[0])
    print("%s: mean velocity %s, relative spread %.1e (allowed %.0e)"
          % ("uniform 8^3" if levels == 0 else "one level around the sphere",
             ", ".join("%.9f" % x for x in u), spread, tolerance))
    if not spread < tolerance:
        failures.append("mean velocities %s differ by %.2e" % (u, spread))
if failures:
    sys.exit("\n".join(failures))
