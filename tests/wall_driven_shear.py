"""A neutrally buoyant disk in the shear flow that two sliding DEM walls
drive (tests/app/wall_driven_shear_2d.prm): the flow sees the walls as
solids. The walls' surfaces at y = -+0.4375 m move at -+0.4375 m/s, G = 1/s. The
reference is the same disk between the faces of a box 0.875 m high sheared
at G (Coupled scene/shear rate), on the same cells (h = 1/32 m) where the
fluid is. The flow's no-slip point lies within 0.12 h of each wall's
surface (tests/unit/test_solid_regions.cc), so the walls' shear rate is
within 0.875 / (0.875 -+ 0.24 h) = 1 -+ 0.0087 of G: at t = 6 s (7.7 time
constants of the start-up) the disk's spin must equal the reference's
within 1%, and its centre stay where it was to 1e-8 m (the two walls' pulls
cancel).
usage: wall_driven_shear.py MELTDEM PRM WORKDIR [MPIEXEC NPROC]"""
import csv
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


def run(name, t):
    d = os.path.join(workdir, name)
    os.makedirs(d)
    open(os.path.join(d, "run.prm"), "w").write(t)
    done = subprocess.run(launcher + [meltdem, "run.prm"], cwd=d,
                          capture_output=True, text=True)
    if done.returncode != 0:
        sys.exit("%s: exit %d\n%s" % (name, done.returncode,
                                      done.stdout[-3000:] + done.stderr[-3000:]))
    return list(csv.DictReader(open(os.path.join(d, "out", "history.csv"))))[-1]


# the reference: no DEM walls, the box's faces at -+0.4375 m sheared at G
reference = re.sub(r"(?ms)^subsection Walls\n.*?^end\n", "", text)
reference = reference.replace("-0.5, -0.5", "-0.5, -0.4375").replace(
    "0.5, 0.5", "0.5, 0.4375").replace("set subdivisions      = 32, 32",
                                       "set subdivisions      = 32, 28")
reference = reference.replace("set walls in the flow = true",
                              "set shear rate        = 1")
walls = run("walls", text)
faces = run("faces", reference)
omega, omega_ref = float(walls["w"]), float(faces["w"])
moved = max(abs(float(walls["x"])), abs(float(walls["y"])))
print("spin between the sliding walls %.6g rad/s at t = %s s, between the "
      "sheared faces %.6g rad/s (%+.3f%%; -G/2 = -0.5); centre moved %.3g m"
      % (omega, walls["time"], omega_ref, 100 * (omega / omega_ref - 1),
         moved))
failures = []
if abs(omega / omega_ref - 1) > 0.01:
    failures.append("the disk turns at %.6g rad/s between the walls, not at "
                    "the reference's %.6g" % (omega, omega_ref))
if moved > 1e-8:
    failures.append("the disk moved by %.3g m" % moved)
if failures:
    sys.exit("\n".join(failures))
