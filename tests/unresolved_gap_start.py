"""No force spike at the start of a coupled run with unresolved gaps, through
the application: tests/app/coupled_restart.prm (three disks of density ratio
3 released at rest 5 mm above the floor of a box of fluid, the gap a sixth
of a cell). The fluid trapped under the disks answers their velocity so
stiffly that the explicit exchange needs a damping mass; measured from two
flow steps it came one step late, and the second step's force was 10.5
weights (5,825 N), the third's -1.7 weights. The first flow step now probes
the response (doc/coupling.md, "Damping mass"). The test requires every
step's total vertical hydrodynamic force to lie between the buoyancy (the
first step's, fluid at rest, to 1e-6) and 1.5 times the disks' weight: the
disks creep down onto the floor, carried by the trapped fluid, so the force
rises from the buoyancy towards the weight (measured 445-600 N against the
weight 555 N).
usage: unresolved_gap_start.py MELTDEM PRM WORKDIR"""
import csv
import math
import os
import re
import shutil
import subprocess
import sys

meltdem, prm, workdir = [os.path.abspath(a) for a in sys.argv[1:4]]
shutil.rmtree(workdir, ignore_errors=True)
os.makedirs(workdir)
text = open(prm).read()
# no checkpoints: only the run itself is tested here
text = re.sub(r"subsection Checkpoint.*?\nend\n", "", text, flags=re.S)
open(os.path.join(workdir, "run.prm"), "w").write(text)
done = subprocess.run([meltdem, "run.prm"], cwd=workdir, capture_output=True,
                      text=True)
if done.returncode != 0:
    sys.exit("exit %d\n%s" % (done.returncode, done.stdout + done.stderr))
n, radius, depth, rho_s, rho_f, g = 3, 0.1, 0.2, 3000.0, 1000.0, 9.81
volume = math.pi * radius**2 * depth
weight, buoyancy = n * rho_s * volume * g, n * rho_f * volume * g
rows = list(csv.DictReader(open(os.path.join(workdir, "out",
                                             "coupling.csv"))))[1:]
forces = [float(r["hydrodynamic_force_y"]) for r in rows]
print("%d flow steps: vertical hydrodynamic force %.1f ... %.1f N (first "
      "%.4f N; weight %.1f N, buoyancy %.4f N)"
      % (len(forces), min(forces), max(forces), forces[0], weight, buoyancy))
failures = []
if not abs(forces[0] / buoyancy - 1) < 1e-6:
    failures.append("the first step's force is not the buoyancy")
for k, f in enumerate(forces):
    if not buoyancy * (1 - 1e-6) <= f <= 1.5 * weight:
        failures.append("step %d: force %.1f N outside [%.1f, %.1f] N"
                        % (k + 1, f, buoyancy, 1.5 * weight))
if "probes the fluid's response" not in done.stdout:
    failures.append("the log does not report the start-up probe")
if len(forces) < 20:
    failures.append("only %d flow steps" % len(forces))
if failures:
    sys.exit("\n".join(failures))
