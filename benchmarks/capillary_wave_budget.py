"""The energy budget of a standing-wave run (statistics.csv of a layer scene
with the columns wave_amplitude a, kinetic_energy E_k, viscous_dissipation D
and force_power P = int f . u), per half period between turning points of a.

The mode's potential energy is E_p = C a^2 with C = ((rho_1 - rho_2) g +
sigma k^2) L / 4 per unit depth (2D). Two balances:

- momentum: R_k = dE_k - int (P - D) dt, the flow step's own energy error;
- force: P = -2 C_eff a da/dt + beta (da/dt)^2 + gamma a^2, fitted over the
  half period. C_eff / C is the discrete surface's stiffness; the beta and
  gamma terms are work the force does that no surface energy pays for (a
  force in phase with the velocity, and a power that does not change sign
  with it, as a force pumping a parasitic current does).

Rates in 1/s, as amplitude rates: x / (2 E T) for an energy x over the half
period T, E = C_eff a_turn^2. damping_dissipation = int D dt / (4 int E_k dt)
is the amplitude's damping the viscous dissipation gives if kinetic and
potential energy are equal on average.

CASE: melt_pool or capillary (capillary_wave_measures.py). Prints CSV:
  half,t_end,damping_amplitude,damping_dissipation,kinetic_residual,
  stiffness_ratio,feed_velocity,feed_displacement
usage: capillary_wave_budget.py CASE statistics.csv"""
import csv
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from capillary_wave_measures import CAPILLARY, MELT_POOL, turning_points  # noqa: E402


def half_periods(case, rows):
    p = {"melt_pool": MELT_POOL, "capillary": CAPILLARY}[case]
    length = 2 * math.pi / p["k"]
    stiffness = ((p["rho1"] - p["rho2"]) * p["g"] +
                 p["sigma"] * p["k"] ** 2) * length / 4

    def column(name):
        return np.array([float(r[name]) for r in rows])

    t, a = column("time"), column("wave_amplitude")
    ek, d = column("kinetic_energy"), column("viscous_dissipation")
    power = column("force_power")
    adot = np.gradient(a, t)
    times, _ = turning_points(t, a)
    # a wave released at rest has a turning point at t ~ 0: a half period
    # needs a few samples for the fit
    marks = [0]
    for x in times:
        i = int(np.argmin(abs(t - x)))
        if i - marks[-1] >= 8:
            marks.append(i)
    out = []
    for i in range(1, len(marks)):
        i1, i2 = marks[i - 1], marks[i]
        s = slice(i1, i2 + 1)
        T = t[i2] - t[i1]
        inner = slice(i1 + 2, i2 - 1)  # np.gradient is one-sided at ends
        basis = np.vstack([a[inner] * adot[inner], adot[inner] ** 2,
                           a[inner] ** 2]).T
        alpha, beta, gamma = np.linalg.lstsq(basis, power[inner],
                                             rcond=None)[0]
        c_eff = -alpha / 2
        energy = c_eff * 0.5 * (a[i1] ** 2 + a[i2] ** 2)
        rate = 1 / (2 * energy * T)
        residual = (ek[i2] - ek[i1]) - (np.trapz(power[s], t[s]) -
                                        np.trapz(d[s], t[s]))
        out.append((i, t[i2], math.log(abs(a[i1] / a[i2])) / T,
                    np.trapz(d[s], t[s]) / (4 * np.trapz(ek[s], t[s])),
                    residual * rate, c_eff / stiffness,
                    np.trapz(beta * adot[inner] ** 2, t[inner]) * rate,
                    np.trapz(gamma * a[inner] ** 2, t[inner]) * rate))
    return out


if __name__ == "__main__":
    if len(sys.argv) != 3 or sys.argv[1] not in ("melt_pool", "capillary"):
        sys.exit(__doc__)
    rows = list(csv.DictReader(open(sys.argv[2])))
    needed = ["wave_amplitude", "kinetic_energy", "viscous_dissipation",
              "force_power"]
    missing = [c for c in needed if not rows or c not in rows[0]]
    if missing:
        sys.exit("capillary_wave_budget.py: %s lacks the column(s) %s (a "
                 "layer scene's statistics.csv of 2026-12-25 or later)" %
                 (sys.argv[2], ", ".join(missing)))
    print("half,t_end,damping_amplitude,damping_dissipation,"
          "kinetic_residual,stiffness_ratio,feed_velocity,feed_displacement")
    for row in half_periods(sys.argv[1], rows):
        print("%d,%.6g,%.4g,%.4g,%.3g,%.4f,%.3g,%.3g" % row)
