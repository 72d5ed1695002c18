#!/usr/bin/env python3
"""Writes the analytic expected outputs of the elastic impact tests
(elastic_impact_3d.output, elastic_impact_2d.output) from the Hertz solution:
  delta_max = (15 m_e v^2 / (16 Y_e sqrt(R_e)))^(2/5),
  t_c = (4/5) sqrt(pi) Gamma(2/5) / Gamma(9/10) delta_max / v,
free flight before the contact, and after it the relative motion mirrored
about t_m = t_start + t_c/2 while the centre of mass moves uniformly."""
import math


def hertz_duration(m_e, r_e, y_e, v):
    d = (15 * m_e * v * v / (16 * y_e * math.sqrt(r_e))) ** 0.4
    return 0.8 * math.sqrt(math.pi) * math.gamma(0.4) / math.gamma(0.9) * d / v


def write(name, dim, particles, E, nu, times):
    """particles: list of (x0, R, m, v0) along x."""
    (xa, ra, ma, va), (xb, rb, mb, vb) = particles
    y_e = E / (2 * (1 - nu * nu))
    m_e, r_e = ma * mb / (ma + mb), ra * rb / (ra + rb)
    v = va - vb
    t_start = ((xb - xa) - ra - rb) / v
    t_m = t_start + 0.5 * hertz_duration(m_e, r_e, y_e, v)
    x_com0 = (ma * xa + mb * xb) / (ma + mb)
    v_com = (ma * va + mb * vb) / (ma + mb)
    cols = ["time", "id", "x", "y", "z", "vx", "vy", "vz", "wx", "wy", "wz", "fx", "fy", "fz", "tx", "ty", "tz"] \
        if dim == 3 else ["time", "id", "x", "y", "vx", "vy", "w", "fx", "fy", "t"]
    with open(name, "w") as f:
        f.write(",".join(cols) + "\n")
        for t in times:
            # relative coordinate r = xb - xa, symmetric about t_m
            s = t if t < t_m else 2 * t_m - t
            r = (xb - xa) - v * s
            r_dot = -v if t < t_m else v
            x_com = x_com0 + v_com * t
            for pid, sign, m in ((0, -1, mb), (1, 1, ma)):
                x = x_com + sign * m / (ma + mb) * r
                vx = v_com + sign * m / (ma + mb) * r_dot
                values = [t, pid, x] + [0] * (dim - 1) + [vx] + [0] * (len(cols) - dim - 3)
                f.write(",".join("%.10g" % q for q in values) + "\n")


times = [k * 1e-4 for k in range(11)]
rho, E, nu = 2500, 1e8, 0.3
m3 = 4 / 3 * math.pi * 1e-9 * rho
write("elastic_impact_3d.output", 3,
      [(-0.0011075, 1e-3, m3, 0.5), (0.0011075, 1e-3, m3, -0.5)], E, nu, times)
disk = lambda r: math.pi * r * r * 1e-3 * rho
write("elastic_impact_2d.output", 2,
      [(-0.001215, 1e-3, disk(1e-3), 1.0), (0.002, 2e-3, disk(2e-3), 0.0)], E, nu, times)
