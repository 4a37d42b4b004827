"""Independent NumPy reference of the pair physics (docs/physics.rst,
sections Geometry to Repulsion).

Written out from the notes, not from the C++ kernels, so that the tests can
fail when the package is wrong.  Pure functions: arrays in, arrays out; LAMMPS
is never imported here.

Conventions: sphere i at x_i with radius a_i, sphere j at x_j; n = (x_i - x_j)/r
points from j to i; h = r - a_i - a_j; forces are those on i (the force on j is
minus it).
"""

import math

import numpy as np

# ---------------------------------------------------------------------------
# Section 1: lubrication resistances, one-sided series
#   a_i = d_i/2, beta = d_j/d_i, xi = h_eff/a_i, L = ln(1/xi)
#   a_sq = a_i [ beta^2/(1+beta)^2 / xi
#              + (1 + 7 beta + beta^2) / (5 (1+beta)^3) L
#              + (1 + 18 beta - 29 beta^2 + 18 beta^3 + beta^4) / (21 (1+beta)^4) xi L ]
#   a_sh = a_i [ 4 beta (2 + beta + 2 beta^2) / (15 (1+beta)^3) L
#              + 4 (16 - 45 beta + 58 beta^2 - 45 beta^3 + 16 beta^4) / (375 (1+beta)^4) xi L ]
#   a_pu =       beta (4 + beta) / (10 (1+beta)^2) L
#              + (32 - 33 beta + 83 beta^2 + 43 beta^3) / (250 (1+beta)^3) xi L
# and Kim & Karrila eq. 9.27 (the 'kim/karrila' pump option, as lubricate/poly):
#   a_pu = 2 beta / (5 (1+beta)) L + 2 (8 + 6 beta + 33 beta^2) / (125 (1+beta)^2) xi L
# ---------------------------------------------------------------------------


def a_squeeze(a, beta, xi):
    L = math.log(1.0 / xi)
    return a * (beta**2 / (1 + beta)**2 / xi
                + (1 + 7 * beta + beta**2) / (5 * (1 + beta)**3) * L
                + (1 + 18 * beta - 29 * beta**2 + 18 * beta**3 + beta**4)
                / (21 * (1 + beta)**4) * xi * L)


def a_shear(a, beta, xi):
    L = math.log(1.0 / xi)
    return a * (4 * beta * (2 + beta + 2 * beta**2) / (15 * (1 + beta)**3) * L
                + 4 * (16 - 45 * beta + 58 * beta**2 - 45 * beta**3 + 16 * beta**4)
                / (375 * (1 + beta)**4) * xi * L)


def a_pump(beta, xi, form="seed"):
    L = math.log(1.0 / xi)
    if form == "seed":
        return (beta * (4 + beta) / (10 * (1 + beta)**2) * L
                + (32 - 33 * beta + 83 * beta**2 + 43 * beta**3) / (250 * (1 + beta)**3) * xi * L)
    return (2 * beta / (5 * (1 + beta)) * L
            + 2 * (8 + 6 * beta + 33 * beta**2) / (125 * (1 + beta)**2) * xi * L)


# Jeffrey & Onishi 1984 (eqs. 3.19, 4.15; series 'jeffrey/onishi'), in their
# variables lambda = a_j / a_i, xi = 2 h / (a_i + a_j), L = ln(1/xi):
#   X^A_11 = 2 l^2/(1+l)^3 / xi + l (1 + 7 l + l^2)/(5 (1+l)^3) L
#            + (1 + 18 l - 29 l^2 + 18 l^3 + l^4)/(42 (1+l)^3) xi L
#   Y^A_11 = 4 l (2 + l + 2 l^2)/(15 (1+l)^3) L
#            + 2 (16 - 45 l + 58 l^2 - 45 l^3 + 16 l^4)/(375 (1+l)^3) xi L
# and the resistances are a_i X^A_11, a_i Y^A_11.

def jo_squeeze_and_shear(ai, aj, h_eff):
    l, xi = aj / ai, 2 * h_eff / (ai + aj)
    L = math.log(1.0 / xi)
    xa = (2 * l**2 / (1 + l)**3 / xi + l * (1 + 7 * l + l**2) / (5 * (1 + l)**3) * L
          + (1 + 18 * l - 29 * l**2 + 18 * l**3 + l**4) / (42 * (1 + l)**3) * xi * L)
    ya = (4 * l * (2 + l + 2 * l**2) / (15 * (1 + l)**3) * L
          + 2 * (16 - 45 * l + 58 * l**2 - 45 * l**3 + 16 * l**4) / (375 * (1 + l)**3) * xi * L)
    return ai * xa, ai * ya


def resistances(ai, aj, h_eff, level="full", form="seed", series="jeffrey/onishi"):
    """Pair coefficients (squeeze [length], shear [length], pump [length^3]),
    each the mean of the series written from i's side and from j's side
    (series 'jeffrey/onishi': squeeze and shear from i's side, which equals
    j's). The pump coefficient includes the d^3 of its side."""
    if level == "none":
        return 0.0, 0.0, 0.0
    sides = [(ai, aj / ai, h_eff / ai), (aj, ai / aj, h_eff / aj)]
    jo_sq, jo_sh = jo_squeeze_and_shear(ai, aj, h_eff)
    sq = jo_sq if series == "jeffrey/onishi" else 0.5 * sum(a_squeeze(a, b, x) for a, b, x in sides)
    if level == "squeeze":
        return sq, 0.0, 0.0
    sh = jo_sh if series == "jeffrey/onishi" else 0.5 * sum(a_shear(a, b, x) for a, b, x in sides)
    pu = 0.5 * sum((2 * a)**3 * a_pump(b, x, form) for a, b, x in sides)
    return sq, sh, pu


# ---------------------------------------------------------------------------
# Geometry and surface velocities
#   dv = v_i - v_j - (a_i w_i + a_j w_j) x n
# ---------------------------------------------------------------------------


def geometry(xi_, xj_, ai, aj):
    d = np.asarray(xi_, float) - np.asarray(xj_, float)
    r = np.linalg.norm(d)
    return d / r, r, r - ai - aj


def surface_velocity(n, vi, vj, wi, wj, ai, aj):
    """Relative velocity of the two surfaces at the gap (i relative to j)."""
    vi, vj, wi, wj = (np.asarray(q, float) for q in (vi, vj, wi, wj))
    return vi - vj - np.cross(ai * wi + aj * wj, n)


def lubrication(n, h, vi, vj, wi, wj, ai, aj, eta, h_min, h_max, level="full", form="seed",
                series="jeffrey/onishi", shear_velocity="surface", lubricate_overlaps=True):
    """Lubrication force on i, its normal and tangential parts, and the
    torques on i and j.
      F_i = -6 pi eta [ a_sq (dv.n) n + a_sh (I - nn) dv ]
      T_i = -pi eta pump (I - nn)(w_i - w_j) - a_i n x F_i
      T_j = +pi eta pump (I - nn)(w_i - w_j) - a_j n x F_i
    zero for h >= h_max, h_eff = max(h, h_min)."""
    zero = np.zeros(3)
    if h >= h_max:
        return dict(f=zero, fn=zero, ft=zero, ti=zero, tj=zero)
    h_eff = max(h, h_min)
    sq, sh, pu = resistances(ai, aj, h_eff, level, form, series)
    if h < 0 and not lubricate_overlaps:
        sq = sh = pu = 0.0
    dv = surface_velocity(n, vi, vj, wi, wj, ai, aj)
    if shear_velocity == "centre":    # the paper's printed (I - nn)(v_i - v_j)
        dv_shear = np.asarray(vi, float) - np.asarray(vj, float)
    else:
        dv_shear = dv
    P = np.eye(3) - np.outer(n, n)
    fn = -6 * math.pi * eta * sq * np.dot(dv, n) * n
    ft = -6 * math.pi * eta * sh * (P @ dv_shear)
    f = fn + ft
    pump = -math.pi * eta * pu * (P @ (np.asarray(wi, float) - np.asarray(wj, float)))
    return dict(f=f, fn=fn, ft=ft, ti=pump - ai * np.cross(n, f), tj=-pump - aj * np.cross(n, f))


def reynolds(eta, a, V, h):
    """Classical squeeze force between equal spheres: (3/2) pi eta a^2 V / h."""
    return 1.5 * math.pi * eta * a * a * V / h


# ---------------------------------------------------------------------------
# Section 3: contact, linear springs with Coulomb cap
#   F^n = k_n delta n, F^t = -k_t u, |F^t| <= mu |F^n| (u rescaled when sliding)
#   T_i = -a_i n x F^t, T_j = -a_j n x F^t
# ---------------------------------------------------------------------------


def contact(n, h, u, kn, kt, mu):
    """Contact force on i, the (possibly rescaled) history, and whether it slides."""
    if h >= 0.0:
        return np.zeros(3), np.zeros(3), np.zeros(3), False
    delta = -h
    fn = kn * delta * n
    ft = -kt * np.asarray(u, float)
    cap = mu * kn * delta
    mag = np.linalg.norm(ft)
    if mag > cap:
        ft = ft * (cap / mag) if mag > 0 else ft * 0
        return fn, ft, -ft / kt, True
    return fn, ft, np.array(u, float), False


# ---------------------------------------------------------------------------
# Section 4: repulsion F^r = k (1/h_eff)^(5/4) n for h < h_max
# ---------------------------------------------------------------------------


def repulsion(n, h, k, h_min, h_max):
    if h >= h_max or k == 0.0:
        return np.zeros(3)
    return k * max(h, h_min)**-1.25 * np.asarray(n, float)


def random_unit(rng):
    v = rng.normal(size=3)
    return v / np.linalg.norm(v)
