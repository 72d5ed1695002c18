"""Linear theory of a small standing wave on the interface of two viscous
fluids, the reference of benchmarks/run_capillary_wave.sh. Two solutions:

prosperetti_amplitude(): the initial-value solution of Prosperetti (1981),
  "Motion of two superposed viscous fluids", Phys. Fluids 24, 1217, for two
  unbounded fluids of equal kinematic viscosity nu, starting from rest with
  the interface at a0 cos(k x):
    a(t)/a0 = 4 (1 - 4 b) nu^2 k^4 / (8 (1 - 4 b) nu^2 k^4 + w0^2) erfc(sqrt(nu k^2 t))
            + sum_i z_i / Z_i w0^2 / (z_i^2 - nu k^2) exp((z_i^2 - nu k^2) t) erfc(z_i sqrt(t)),
  b = rho1 rho2 / (rho1 + rho2)^2, w0^2 = (sigma k^3 + (rho1 - rho2) g k) / (rho1 + rho2),
  z_i the four roots of
    z^4 - 4 b sqrt(k^2 nu) z^3 + 2 (1 - 6 b) k^2 nu z^2 + 4 (1 - 3 b) (k^2 nu)^(3/2) z
        + (1 - 4 b) nu^2 k^4 + w0^2 = 0,
  Z_i = prod_{j != i} (z_j - z_i). exp(z^2 t) erfc(z sqrt t) = w(i z sqrt t) with
  w the Faddeeva function, so that no term overflows.

normal_mode(): the slowest-decaying normal mode exp(s t) cos(k x) of two
  layers of finite depth, lower fluid 1 on -h1 < y < 0, upper fluid 2 on
  0 < y < h2, each with its own density and viscosity, between walls with no
  slip or free slip, linearised Navier-Stokes (derived here, not taken from a
  paper): in each layer the vertical velocity V(y) cos(k x) exp(s t) solves
  (D^2 - k^2)(D^2 - k^2 - s/nu) V = 0, so V is a sum of exp(+-k y) and
  exp(+-m y), m^2 = k^2 + s/nu; the horizontal velocity is -V'/k sin(k x), the
  pressure perturbation (mu (V''' - k^2 V') - rho s V') / k^2 cos(k x). At the
  interface: V and V' continuous, the shear stress mu (V'' + k^2 V)
  continuous, s eta = V(0), and the normal stresses
    P1 - P2 + 2 mu2 V2' - 2 mu1 V1' = (sigma k^2 + (rho1 - rho2) g) eta;
  at a wall V = 0 and V' = 0 (no slip) or V'' = 0 (free slip). s is the root
  of the 9 x 9 determinant nearest the inviscid mode; the period is
  2 pi / Im s, the amplitude's damping rate -Re s. The exponentials are
  written from the layer's far end so that none exceeds one.

Both are checked against each other by `capillary_wave_theory.py check`
(deep layers of equal nu: the normal mode's frequency and damping against a
fit of the long-time Prosperetti amplitude) and against the inviscid
dispersion relation. Units are SI or any consistent set.
"""
import cmath
import math
import sys

import numpy as np
from scipy.special import wofz


def prosperetti_amplitude(t, k, rho1, rho2, nu, sigma, g=0.0, a0=1.0):
    """a(t) of Prosperetti (1981) for equal kinematic viscosity nu (array t)."""
    t = np.asarray(t, dtype=float)
    b = rho1 * rho2 / (rho1 + rho2) ** 2
    w0sq = (sigma * k**3 + (rho1 - rho2) * g * k) / (rho1 + rho2)
    q = k * k * nu
    roots = np.roots([1.0, -4 * b * math.sqrt(q), 2 * (1 - 6 * b) * q,
                      4 * (1 - 3 * b) * q**1.5, (1 - 4 * b) * q * q + w0sq])
    a = (4 * (1 - 4 * b) * q * q / (8 * (1 - 4 * b) * q * q + w0sq) *
         np.real(wofz(1j * np.sqrt(q * t))) * np.exp(-q * t))
    a = a.astype(complex)
    for i, z in enumerate(roots):
        Z = np.prod([zj - z for j, zj in enumerate(roots) if j != i])
        a = a + z / Z * w0sq / (z * z - q) * np.exp(-q * t) * wofz(1j * z * np.sqrt(t))
    return a0 * np.real(a)


def _layer_rows(lam, c, y, rho, mu, s, k):
    """V, V', V'', P, shear of exp(lam (y - c)) at y."""
    e = cmath.exp(lam * (y - c))
    return {
        "V": e,
        "dV": lam * e,
        "d2V": lam * lam * e,
        "P": (mu * (lam**2 - k * k) - rho * s) * lam * e / (k * k),
        "shear": mu * (lam * lam + k * k) * e,
    }


def _matrix(s, k, rho1, mu1, h1, rho2, mu2, h2, sigma, g, bottom, top):
    m1 = cmath.sqrt(k * k + s * rho1 / mu1)
    m2 = cmath.sqrt(k * k + s * rho2 / mu2)
    if m1.real < 0:
        m1 = -m1
    if m2.real < 0:
        m2 = -m2
    # basis of each layer: (rate, reference point), each at most 1 inside
    basis1 = [(k, 0.0), (-k, -h1), (m1, 0.0), (-m1, -h1)]
    basis2 = [(-k, 0.0), (k, h2), (-m2, 0.0), (m2, h2)]
    M = np.zeros((9, 9), dtype=complex)
    row = 0

    def wall(basis, offset, y, kind):
        nonlocal row
        for key in ("V", "dV" if kind == "no slip" else "d2V"):
            for j, (lam, c) in enumerate(basis):
                M[row, offset + j] = _layer_rows(lam, c, y, 1, 1, s, k)[key]
            row += 1

    wall(basis1, 0, -h1, bottom)
    wall(basis2, 4, h2, top)
    r1 = [_layer_rows(lam, c, 0.0, rho1, mu1, s, k) for lam, c in basis1]
    r2 = [_layer_rows(lam, c, 0.0, rho2, mu2, s, k) for lam, c in basis2]
    for key in ("V", "dV", "shear"):
        for j in range(4):
            M[row, j] = r1[j][key]
            M[row, 4 + j] = -r2[j][key]
        row += 1
    for j in range(4):  # normal stress
        M[row, j] = r1[j]["P"] - 2 * mu1 * r1[j]["dV"]
        M[row, 4 + j] = -r2[j]["P"] + 2 * mu2 * r2[j]["dV"]
    M[row, 8] = -(sigma * k * k + (rho1 - rho2) * g)
    row += 1
    for j in range(4):  # kinematic: V(0) - s eta = 0
        M[row, j] = r1[j]["V"]
    M[row, 8] = -s
    return M


def inviscid_mode(k, rho1, h1, rho2, h2, sigma, g):
    """omega^2 = (sigma k^3 + (rho1 - rho2) g k) / (rho1 coth(k h1) + rho2 coth(k h2))."""
    return math.sqrt((sigma * k**3 + (rho1 - rho2) * g * k) /
                     (rho1 / math.tanh(k * h1) + rho2 / math.tanh(k * h2)))


def normal_mode(k, rho1, mu1, h1, rho2, mu2, h2, sigma, g=0.0,
                bottom="no slip", top="no slip"):
    """(omega, damping rate) of the normal mode: s = -damping + i omega."""
    w = inviscid_mode(k, rho1, h1, rho2, h2, sigma, g)

    def f(s):
        M = _matrix(s, k, rho1, mu1, h1, rho2, mu2, h2, sigma, g, bottom, top)
        # scale the columns: the determinant's root does not change
        M = M / np.maximum(np.abs(M).max(axis=0), 1e-300)
        return np.linalg.det(M)

    # secant iteration from the inviscid mode with a small viscous damping
    s0 = complex(-2 * (mu1 + mu2) / (rho1 + rho2) * k * k, w)
    s1 = s0 * (1 + 1e-3)
    f0, f1 = f(s0), f(s1)
    for _ in range(200):
        if f1 == f0:
            break
        s2 = s1 - f1 * (s1 - s0) / (f1 - f0)
        s0, f0 = s1, f1
        s1, f1 = s2, f(s2)
        if abs(s1 - s0) < 1e-13 * abs(s1):
            break
    else:
        raise RuntimeError("normal_mode: the secant iteration did not converge")
    return s1.imag, -s1.real


def _check():
    # Popinet's capillary wave: lambda 1, rho 1 / 1, sigma 1, La = 3000
    k, nu, sigma = 2 * math.pi, 0.0182571749236, 1.0
    w0 = math.sqrt(sigma * k**3 / 2)
    t = np.linspace(0, 25 / w0, 4001)
    a = prosperetti_amplitude(t, k, 1.0, 1.0, nu, sigma, 0.0, 0.01)
    print("Prosperetti a(0) = %.12f (0.01), w0 = %.10f" % (a[0], w0))
    w, gamma = normal_mode(k, 1.0, nu, 10.0, 1.0, nu, 10.0, sigma, 0.0,
                           "free slip", "free slip")
    # the amplitude's turning points late in the run against the mode's
    late = t > 10 / w0
    tt, aa = t[late], a[late]
    ext = [i for i in range(1, len(aa) - 1)
           if (aa[i] - aa[i - 1]) * (aa[i + 1] - aa[i]) < 0]
    period = 2 * np.mean(np.diff(tt[ext]))
    decay = -np.polyfit(tt[ext], np.log(np.abs(aa[ext])), 1)[0]
    print("normal mode: period %.6f, damping %.6f; Prosperetti late: %.6f, %.6f"
          % (2 * math.pi / w, gamma, period, decay))
    w_inv = inviscid_mode(k, 1.0, 10.0, 1.0, 10.0, sigma, 0.0)
    w_mode, g_mode = normal_mode(k, 1.0, 1e-9, 10.0, 1.0, 1e-9, 10.0, sigma)
    print("nearly inviscid: %.10f against %.10f, damping %.3e" % (w_mode, w_inv, g_mode))


if __name__ == "__main__":
    if sys.argv[1:] == ["check"]:
        _check()
    else:
        print(__doc__)
