"""The momentum balance of a whole coupled step, through the application:
tests/app/momentum_balance_2d.prm (a disk set moving in a fluid at rest in a
fully periodic box, nothing acting from outside). coupling.csv gives, after
every flow step n, the fluid's momentum M^n over the whole box, the
particle's m v^n and the momentum rho_f V v of the fluid inside it. The
discrete scheme conserves, exactly up to the solver and to treating the
fluid inside the particle as rigid (I^n = rho_f V v at the flow step),

  Q^N = m v^N + G(M)^N - G(I)^N - m_v (1.5 v^(N-1) - 0.5 v^(N-2) - v^N)
      = m v^0 + 0.5 (M^1 + M^0) - 0.5 (I^1 + I^0),

G(X)^N = 1.5 X^N - 0.5 X^(N-1) the quantity BDF2 steps conserve (its first
step is BDF1, whence the start-up term), m_v = c_v rho_f V the virtual mass
(its lagged compensation telescopes to the last term), for N >= 2
(doc/coupling.md, "Momentum of the whole system"). Tolerance 2e-3 of the
initial momentum (measured: 7e-4 at N = 2, 1.6e-4 after). The test also
requires that the exchange is large (the fluid ends with more than half the
momentum), so that the balance is not met trivially.
usage: momentum_balance.py MELTDEM PRM WORKDIR"""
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
shutil.copy(prm, os.path.join(workdir, "run.prm"))
shutil.copy(prm.replace(".prm", ".csv"), workdir)
done = subprocess.run([meltdem, "run.prm"], cwd=workdir, capture_output=True,
                      text=True)
if done.returncode != 0:
    sys.exit("exit %d\n%s" % (done.returncode, done.stdout + done.stderr))
c_v = float(re.search(r"virtual mass coefficient ([0-9.e+-]+)",
                      done.stdout).group(1))
rho_f, rho_s, radius, depth = 1.0, 2.0, 0.1, 0.2
rho_V = rho_f * math.pi * radius**2 * depth
m, m_v = rho_s / rho_f * rho_V, c_v * rho_V
rows = list(csv.DictReader(open(os.path.join(workdir, "out",
                                             "coupling.csv"))))
failures = []
for axis in "xy":
    M = [float(r["fluid_momentum_" + axis]) for r in rows]
    p = [float(r["particle_momentum_" + axis]) for r in rows]
    I = [float(r["inner_fluid_momentum_" + axis]) for r in rows]
    v = [x / m for x in p]
    P0 = p[0]
    start = 0.5 * (M[1] + M[0]) - 0.5 * (I[1] + I[0])
    worst = 0
    for n in range(2, len(rows)):
        Q = (p[n] + 1.5 * M[n] - 0.5 * M[n - 1] - 1.5 * I[n] + 0.5 * I[n - 1]
             - m_v * (1.5 * v[n - 1] - 0.5 * v[n - 2] - v[n]))
        worst = max(worst, abs((Q - start) / P0 - 1))
    print("%s: %d flow steps, largest |Q - Q_0| / (m v_0) = %.2e; fluid "
          "momentum at the end %.3f m v_0, particle %.3f m v_0"
          % (axis, len(rows) - 1, worst, M[-1] / P0, p[-1] / P0))
    if not worst < 2e-3:
        failures.append("%s: the momentum of the system changed by %.2e of "
                        "the initial (tolerance 2e-3)" % (axis, worst))
    if not M[-1] > 0.5 * P0:
        failures.append("%s: the fluid took up only %.3f of the momentum"
                        % (axis, M[-1] / P0))
if failures:
    sys.exit("\n".join(failures))
