"""The measures of a standing-wave run (statistics.csv of a layer scene,
column wave_amplitude: the amplitude of the surface's cosine mode) against
linear theory (capillary_wave_theory.py):

- the RMS over the run of a(t) - a_ref(t), relative to the initial amplitude
  (a_ref: Prosperetti's initial-value solution; only for the capillary wave,
  whose fluids have equal kinematic viscosity and unbounded depth);
- the period, twice the mean spacing of the amplitude's turning points after
  the first, and the damping rate, the slope of ln |a| over them, each
  against the same measures of a_ref (capillary wave) or against the box's
  viscous normal mode (melt pool: unequal viscosities, finite depth, no-slip
  bottom and top).

CASE capillary: parameter_files/two_phase_capillary_wave.prm; CASE melt_pool:
parameter_files/two_phase_melt_pool.prm (any amplitude; the reference is the
small-amplitude limit). Prints one CSV row:
  a0,rms_error,period,period_reference,period_error,damping,damping_reference,damping_error
usage: capillary_wave_measures.py CASE statistics.csv"""
import csv
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from capillary_wave_theory import normal_mode, prosperetti_amplitude  # noqa: E402

# the scenes' physical parameters (their prm files)
CAPILLARY = dict(k=2 * math.pi, rho1=1.0, rho2=1.0, nu=0.0182571749236,
                 sigma=1.0, g=0.0)
MELT_POOL = dict(k=2 * math.pi / 1e-3, rho1=4000.0, mu1=4e-3, h1=0.25e-3,
                 rho2=1.6, mu2=2.3e-5, h2=0.25e-3, sigma=1.5, g=9.81,
                 bottom="no slip", top="no slip")


def turning_points(t, a):
    """Times and values of the local extrema of a(t) after t = 0 (parabola
    through each extremum and its neighbours)."""
    times, values = [], []
    for i in range(1, len(a) - 1):
        if (a[i] - a[i - 1]) * (a[i + 1] - a[i]) < 0:
            c = np.polyfit(t[i - 1:i + 2] - t[i], a[i - 1:i + 2], 2)
            dt = -c[1] / (2 * c[0]) if c[0] != 0 else 0.0
            times.append(t[i] + dt)
            values.append(np.polyval(c, dt))
    return np.array(times), np.array(values)


def period_and_damping(t, a):
    times, values = turning_points(t, a)
    if len(times) < 3:
        return float("nan"), float("nan")
    times, values = times[1:], values[1:]  # the first carries the start-up
    period = 2 * np.mean(np.diff(times))
    damping = -np.polyfit(times, np.log(np.abs(values)), 1)[0]
    return period, damping


def measures(case, rows):
    t = np.array([float(r["time"]) for r in rows])
    a = np.array([float(r["wave_amplitude"]) for r in rows])
    a0 = a[0]
    period, damping = period_and_damping(t, a)
    if case == "capillary":
        p = CAPILLARY
        reference = prosperetti_amplitude(t, p["k"], p["rho1"], p["rho2"],
                                          p["nu"], p["sigma"], p["g"], a0)
        rms = math.sqrt(np.mean((a - reference) ** 2)) / abs(a0)
        fine = np.linspace(0, t[-1], 20001)
        period_ref, damping_ref = period_and_damping(
            fine, prosperetti_amplitude(fine, p["k"], p["rho1"], p["rho2"],
                                        p["nu"], p["sigma"], p["g"], a0))
    elif case == "melt_pool":
        omega, damping_ref = normal_mode(**MELT_POOL)
        period_ref = 2 * math.pi / omega
        rms = float("nan")
    else:
        sys.exit("capillary_wave_measures.py: CASE '%s' is neither capillary "
                 "nor melt_pool" % case)
    return (a0, rms, period, period_ref, period / period_ref - 1, damping,
            damping_ref, damping / damping_ref - 1)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    rows = list(csv.DictReader(open(sys.argv[2])))
    if not rows or "wave_amplitude" not in rows[0]:
        sys.exit("capillary_wave_measures.py: %s has no wave_amplitude column "
                 "(not a layer scene?)" % sys.argv[2])
    print(",".join("%.6g" % v for v in measures(sys.argv[1], rows)))
