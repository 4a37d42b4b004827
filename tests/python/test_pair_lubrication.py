"""Lubrication of two explicitly placed spheres against the formulas of
docs/physics.rst, sections Geometry and Lubrication (reference.py, NumPy),
after `run 0`.

Written out once more, forces and torques on i (n from j to i):
    dv   = v_i - v_j - (a_i w_i + a_j w_j) x n
    F_i  = -6 pi eta [ a_sq (dv.n) n + a_sh (I - nn) dv ]      F_j = -F_i
    T_i  = -pi eta pump (I - nn)(w_i - w_j) - a_i n x F_i
    T_j  = +pi eta pump (I - nn)(w_i - w_j) - a_j n x F_i
with each resistance the mean of the series written from i's side and from
j's side, h_eff = max(h, h_min), nothing for h >= h_max.
"""

import math

import numpy as np
import pytest

import reference as ref
from conftest import coeff_line, new_lammps, per_atom, place_spheres, run_deck, sphere_commands

ETA, H_MIN, H_MAX = 0.1, 1e-3, 0.05
# no contact stiffness matters here (gaps > 0), no repulsion
LUB_COEFFS = (ETA, H_MIN, H_MAX, 20000.0, 20000.0 * 2 / 7, 0.2, 0.0)
GAPS = [1e-4, 5e-4, 1e-3, 3e-3, 1e-2, 3e-2, 0.0499]
RATIOS = [1.0, 1.4]
XJ = np.array([0.31, -0.27, 0.12])


def two_spheres(ai, aj, n, h, vi=(0, 0, 0), vj=(0, 0, 0), wi=(0, 0, 0), wj=(0, 0, 0),
                coeffs=LUB_COEFFS, style="pair_style lubcontact", swap=False, newton="on"):
    """Forces, torques and positions of spheres i, j (in that order) after run 0.
    swap=True creates j first, so that LAMMPS's atom 1 (and, in a half list,
    usually its 'i') is the other sphere."""
    xi = XJ + (ai + aj + h) * np.asarray(n)
    spheres = [dict(x=xi, d=2 * ai, v=vi, w=wi), dict(x=XJ, d=2 * aj, v=vj, w=wj)]
    if swap:
        spheres = spheres[::-1]
    lmp = new_lammps()
    place_spheres(lmp, spheres, pair_style=style, pair_coeff=coeff_line(coeffs), newton=newton)
    lmp.command("run 0")
    out = {q: per_atom(lmp, q) for q in ("f", "torque", "x")}
    lmp.close()
    if swap:
        out = {q: a[::-1].copy() for q, a in out.items()}
    return out


def expected(out, ai, aj, vi, vj, wi, wj, coeffs=LUB_COEFFS, level="full", form="seed",
             series="jeffrey/onishi"):
    n, r, h = ref.geometry(out["x"][0], out["x"][1], ai, aj)
    return ref.lubrication(n, h, vi, vj, wi, wj, ai, aj, coeffs[0], coeffs[1], coeffs[2],
                           level, form, series)


def assert_vec(actual, wanted, rtol=1e-9, scale=None):
    scale = max(np.abs(wanted).max(), 1e-300) if scale is None else scale
    np.testing.assert_allclose(actual, wanted, rtol=rtol, atol=rtol * scale)


def case(seed):
    rng = np.random.default_rng(seed)
    n = ref.random_unit(rng)
    vi, vj, wi, wj = 0.1 * rng.normal(size=(4, 3))
    return n, vi, vj, wi, wj


# ---------------------------------------------------------------------------


def test_reference_squeeze_is_reynolds_at_leading_order():
    # sanity of the reference itself: the symmetrised leading term for equal
    # spheres is a^2/(4h), i.e. F = (3/2) pi eta a^2 V / h
    a, h = 0.5, 1e-9
    sq, _, _ = ref.resistances(a, a, h)
    assert 6 * math.pi * ETA * sq / ref.reynolds(ETA, a, 1.0, h) == pytest.approx(1.0, rel=1e-6)


def test_one_sided_series_really_differ_for_unequal_spheres():
    # otherwise the swap and symmetry tests below could not tell a one-sided
    # implementation from the symmetrised one
    ai, aj, h = 0.5, 0.7, 1e-2
    side_i = ref.a_shear(ai, aj / ai, h / ai)
    side_j = ref.a_shear(aj, ai / aj, h / aj)
    assert abs(side_i - side_j) > 1e-2 * abs(side_i + side_j)
    pump_i = (2 * ai)**3 * ref.a_pump(aj / ai, h / ai)
    pump_j = (2 * aj)**3 * ref.a_pump(ai / aj, h / aj)
    assert abs(pump_i - pump_j) > 1e-2 * abs(pump_i + pump_j)


@pytest.mark.parametrize("beta", RATIOS)
@pytest.mark.parametrize("h", GAPS)
def test_squeeze_force_for_approach(beta, h):
    ai, aj = 0.5, 0.5 * beta
    n = ref.random_unit(np.random.default_rng(1))
    vi, vj = -0.07 * n, 0.03 * n      # closing at 0.1
    out = two_spheres(ai, aj, n, h, vi=vi, vj=vj)
    want = expected(out, ai, aj, vi, vj, np.zeros(3), np.zeros(3))
    assert np.dot(want["f"], n) > 0    # pushes the approaching spheres apart
    assert_vec(out["f"][0], want["f"])
    assert np.array_equal(out["f"][1], -out["f"][0])
    # purely normal: no torque
    assert np.abs(out["torque"]).max() <= 1e-12 * np.abs(want["f"]).max()


@pytest.mark.parametrize("beta", RATIOS)
@pytest.mark.parametrize("h", GAPS)
def test_shear_force_and_lever_arm_torques_for_sliding(beta, h):
    ai, aj = 0.5, 0.5 * beta
    rng = np.random.default_rng(2)
    n = ref.random_unit(rng)
    t = np.cross(n, ref.random_unit(rng))
    t /= np.linalg.norm(t)
    vi = 0.1 * t
    out = two_spheres(ai, aj, n, h, vi=vi)
    want = expected(out, ai, aj, vi, np.zeros(3), np.zeros(3), np.zeros(3))
    assert np.dot(want["f"], t) < 0   # resists the sliding
    assert_vec(out["f"][0], want["f"])
    assert_vec(out["f"][1], -want["f"])
    assert_vec(out["torque"][0], want["ti"])
    assert_vec(out["torque"][1], want["tj"])
    # lever arms: the torques are a_i and a_j times the same n x F
    np.testing.assert_allclose(out["torque"][1] * ai, out["torque"][0] * aj, rtol=1e-12,
                               atol=1e-14 * np.abs(out["torque"]).max())


@pytest.mark.parametrize("beta", RATIOS)
@pytest.mark.parametrize("h", GAPS)
def test_pump_torque_for_counter_rotation(beta, h):
    ai, aj = 0.5, 0.5 * beta
    rng = np.random.default_rng(3)
    n = ref.random_unit(rng)
    axis = np.cross(n, ref.random_unit(rng))
    axis /= np.linalg.norm(axis)
    wi, wj = 0.2 * axis, -0.2 * axis
    out = two_spheres(ai, aj, n, h, wi=wi, wj=wj)
    want = expected(out, ai, aj, np.zeros(3), np.zeros(3), wi, wj)
    assert_vec(out["torque"][0], want["ti"])
    assert_vec(out["torque"][1], want["tj"])
    assert_vec(out["f"][0], want["f"], scale=max(np.abs(want["f"]).max(), 1e-12))
    if beta == 1.0:
        # equal spheres counter-rotating: the surfaces move together, only the
        # pump couple acts, equal and opposite
        assert np.abs(out["f"]).max() <= 1e-13
        sq, sh, pu = ref.resistances(ai, aj, max(h, H_MIN))
        assert_vec(out["torque"][0], -math.pi * ETA * pu * (wi - wj))
        assert_vec(out["torque"][1], -out["torque"][0])


@pytest.mark.parametrize("form", ["seed", "kim/karrila"])
@pytest.mark.parametrize("beta", RATIOS)
@pytest.mark.parametrize("h", [1e-4, 2e-3, 2e-2])
def test_general_motion(beta, h, form):
    ai, aj = 0.5, 0.5 * beta
    n, vi, vj, wi, wj = case(int(1000 * beta + 1e5 * h))
    out = two_spheres(ai, aj, n, h, vi, vj, wi, wj, style="pair_style lubcontact pump " + form)
    want = expected(out, ai, aj, vi, vj, wi, wj, form=form)
    assert_vec(out["f"][0], want["f"])
    assert np.array_equal(out["f"][1], -out["f"][0])
    assert_vec(out["torque"][0], want["ti"])
    assert_vec(out["torque"][1], want["tj"])


@pytest.mark.parametrize("series,other", [("jeffrey/onishi", "paper"), ("paper", "jeffrey/onishi")])
@pytest.mark.parametrize("beta", RATIOS)
@pytest.mark.parametrize("h", [1e-4, 2e-3, 2e-2])
def test_series(beta, h, series, other):
    ai, aj = 0.5, 0.5 * beta
    n, vi, vj, wi, wj = case(int(1000 * beta + 1e5 * h))
    out = two_spheres(ai, aj, n, h, vi, vj, wi, wj, style=f"pair_style lubcontact series {series}")
    want = expected(out, ai, aj, vi, vj, wi, wj, series=series)
    assert_vec(out["f"][0], want["f"])
    assert np.array_equal(out["f"][1], -out["f"][0])
    assert_vec(out["torque"][0], want["ti"])
    assert_vec(out["torque"][1], want["tj"])
    alternative = expected(out, ai, aj, vi, vj, wi, wj, series=other)
    if beta == 1.0:    # equal spheres: one series
        assert_vec(want["f"], alternative["f"], rtol=1e-13)
    else:              # so that the test above can tell the two apart
        assert np.abs(want["f"] - alternative["f"]).max() > 1e-5 * np.abs(alternative["f"]).max()


@pytest.mark.parametrize("beta", RATIOS)
@pytest.mark.parametrize("h", [-2e-4, 5e-4, 2e-2])
@pytest.mark.parametrize("shear,overlaps", [("centre", "yes"), ("surface", "no"),
                                            ("centre", "no")])
def test_shear_velocity_and_lubricate_overlaps(beta, h, shear, overlaps):
    ai, aj = 0.5, 0.5 * beta
    n, vi, vj, wi, wj = case(int(1000 * beta + 1e5 * abs(h)) + 3)
    style = f"pair_style lubcontact shear_velocity {shear} lubricate_overlaps {overlaps}"
    out = two_spheres(ai, aj, n, h, vi, vj, wi, wj, style=style)
    nn, r, hh = ref.geometry(out["x"][0], out["x"][1], ai, aj)
    want = ref.lubrication(nn, hh, vi, vj, wi, wj, ai, aj, ETA, H_MIN, H_MAX,
                           shear_velocity=shear, lubricate_overlaps=(overlaps == "yes"))
    f, t = want["f"], want["ti"]
    if hh < 0:    # plus the (history-free, run 0) contact spring
        fn, ft, _, _ = ref.contact(nn, hh, np.zeros(3), *LUB_COEFFS[3:6])
        f = f + fn + ft
    assert_vec(out["f"][0], f)
    assert_vec(out["torque"][0], t, scale=np.abs(want["ti"]).max() + 1e-300)
    default = ref.lubrication(nn, hh, vi, vj, wi, wj, ai, aj, ETA, H_MIN, H_MAX)
    if shear == "centre" or (overlaps == "no" and hh < 0):    # the option matters here
        assert np.abs(default["f"] - want["f"]).max() > 1e-6 * np.abs(default["f"]).max()


@pytest.mark.parametrize("ai, aj, h", [(0.7, 0.7, 0.06), (0.3, 0.35, 8e-4), (0.3, 0.35, 3e-3)])
def test_gap_scale_diameter_scales_h_min_and_h_max_by_the_pairs_diameter(ai, aj, h):
    # h_min and h_max times the harmonic-mean diameter 2 d_i d_j / (d_i + d_j):
    # 1.4 for the first pair, whose gap is beyond h_max but within 1.4 h_max
    # (so the neighbour cutoff must reach it), 0.646 for the others (the first
    # gap between 0.646 h_min and h_min)
    d_ij = 4 * ai * aj / (ai + aj)
    n, vi, vj, wi, wj = case(int(1e4 * h) + 21)
    out = two_spheres(ai, aj, n, h, vi, vj, wi, wj, style="pair_style lubcontact gap_scale diameter")
    nn, r, hh = ref.geometry(out["x"][0], out["x"][1], ai, aj)
    want = ref.lubrication(nn, hh, vi, vj, wi, wj, ai, aj, ETA, H_MIN * d_ij, H_MAX * d_ij)
    assert_vec(out["f"][0], want["f"])
    assert_vec(out["torque"][0], want["ti"])
    absolute = two_spheres(ai, aj, n, h, vi, vj, wi, wj)
    if h > H_MAX or h < H_MIN:    # there the scale matters
        assert np.abs(absolute["f"][0] - out["f"][0]).max() > 0.05 * np.abs(want["f"]).max()
    else:                          # lubricated either way: the same force
        assert_vec(out["f"][0], absolute["f"][0], rtol=1e-12)


def test_pump_forms_differ():
    # the pump option really switches the series (so the test above checks both)
    ai, aj, h = 0.5, 0.7, 2e-3
    n, vi, vj, wi, wj = case(5)
    seed = two_spheres(ai, aj, n, h, vi, vj, wi, wj, style="pair_style lubcontact pump seed")
    kk = two_spheres(ai, aj, n, h, vi, vj, wi, wj, style="pair_style lubcontact pump kim/karrila")
    assert np.abs(seed["torque"] - kk["torque"]).max() > 1e-3 * np.abs(seed["torque"]).max()
    np.testing.assert_allclose(seed["f"], kk["f"], rtol=1e-14)


def test_squeeze_level_has_no_shear_or_pump():
    ai, aj, h = 0.5, 0.7, 2e-3
    n, vi, vj, wi, wj = case(6)
    out = two_spheres(ai, aj, n, h, vi, vj, wi, wj,
                      style="pair_style lubcontact lubrication squeeze")
    want = expected(out, ai, aj, vi, vj, wi, wj, level="squeeze")
    assert_vec(out["f"][0], want["f"])
    assert np.abs(np.cross(n, out["f"][0])).max() <= 1e-12 * np.abs(out["f"]).max()
    assert np.abs(out["torque"]).max() <= 1e-12 * np.abs(out["f"]).max()
    none = two_spheres(ai, aj, n, h, vi, vj, wi, wj, style="pair_style lubcontact lubrication none")
    assert np.abs(none["f"]).max() == 0.0 and np.abs(none["torque"]).max() == 0.0


def velocities_after_a_run(level, thermo_every):
    ai, aj, h = 0.5, 0.7, 2e-3
    n, vi, vj, wi, wj = case(8)
    xi = XJ + (ai + aj + h) * np.asarray(n)
    lmp = new_lammps()
    place_spheres(lmp, [dict(x=xi, d=2 * ai, v=vi, w=wi), dict(x=XJ, d=2 * aj, v=vj, w=wj)],
                  pair_style=f"pair_style lubcontact lubrication {level}",
                  pair_coeff=coeff_line(LUB_COEFFS),
                  extra=["fix move all nve/sphere", "timestep 1e-4",
                         f"thermo {thermo_every}", "thermo_style custom step pe press"])
    start = {q: per_atom(lmp, q) for q in ("v", "omega")}
    lmp.command("run 40")
    end = {q: per_atom(lmp, q) for q in ("v", "omega")}
    lmp.close()
    return start, end


@pytest.mark.parametrize("level", ["none", "squeeze", "full"])
def test_steps_that_tally_nothing_give_the_same_motion(level):
    # steps without energy, virial or observers take a shorter path when there
    # is no lubrication and no repulsion; a pair inside h_max that does not
    # touch must move the same as when every step tallies (thermo 1)
    start, every = velocities_after_a_run(level, 1)
    _, rarely = velocities_after_a_run(level, 0)
    for q in ("v", "omega"):
        np.testing.assert_allclose(rarely[q], every[q], rtol=1e-13, atol=1e-15)
    damped = np.abs(every["v"] - start["v"]).max()
    if level == "none":
        assert damped == 0.0
    else:
        assert damped > 1e-3 * np.abs(start["v"]).max()


@pytest.mark.parametrize("beta", RATIOS)
@pytest.mark.parametrize("h", [1e-4, 3e-3, 3e-2])
def test_swapping_i_and_j_gives_the_same_forces(beta, h):
    ai, aj = 0.5, 0.5 * beta
    n, vi, vj, wi, wj = case(7)
    one = two_spheres(ai, aj, n, h, vi, vj, wi, wj)
    other = two_spheres(ai, aj, n, h, vi, vj, wi, wj, swap=True)
    for q in ("f", "torque"):
        np.testing.assert_allclose(other[q], one[q], rtol=1e-12,
                                   atol=1e-13 * np.abs(one[q]).max())
    assert np.array_equal(one["f"][1], -one["f"][0])
    assert np.array_equal(other["f"][1], -other["f"][0])


@pytest.mark.parametrize("beta", RATIOS)
def test_newton_off_gives_the_same_forces(beta):
    ai, aj, h = 0.5, 0.5 * beta, 4e-3
    n, vi, vj, wi, wj = case(8)
    on = two_spheres(ai, aj, n, h, vi, vj, wi, wj, newton="on")
    off = two_spheres(ai, aj, n, h, vi, vj, wi, wj, newton="off")
    for q in ("f", "torque"):
        np.testing.assert_allclose(off[q], on[q], rtol=1e-12, atol=1e-13 * np.abs(on[q]).max())


@pytest.mark.parametrize("beta", RATIOS)
@pytest.mark.parametrize("h", [1e-5, 1e-4, 5e-4, 0.999e-3])
def test_below_h_min_the_force_is_that_at_h_min(beta, h):
    ai, aj = 0.5, 0.5 * beta
    n, vi, vj, wi, wj = case(9)
    below = two_spheres(ai, aj, n, h, vi, vj, wi, wj)
    at = two_spheres(ai, aj, n, H_MIN, vi, vj, wi, wj)
    for q in ("f", "torque"):
        np.testing.assert_allclose(below[q], at[q], rtol=1e-9, atol=1e-9 * np.abs(at[q]).max())
    # and it is finite and large: the regularised singular squeeze
    sq, _, _ = ref.resistances(ai, aj, H_MIN)
    assert sq > 10 * ai


@pytest.mark.parametrize("beta", RATIOS)
def test_regularisation_holds_while_overlapping(beta):
    # h < 0: lubrication at h_min plus the (history-free, run 0) contact spring
    ai, aj, h = 0.5, 0.5 * beta, -2e-4
    n, vi, vj, wi, wj = case(10)
    out = two_spheres(ai, aj, n, h, vi, vj, wi, wj)
    nn, r, hh = ref.geometry(out["x"][0], out["x"][1], ai, aj)
    lub = ref.lubrication(nn, hh, vi, vj, wi, wj, ai, aj, ETA, H_MIN, H_MAX)
    at_hmin = ref.lubrication(nn, H_MIN, vi, vj, wi, wj, ai, aj, ETA, H_MIN, H_MAX)
    assert_vec(lub["f"], at_hmin["f"], rtol=1e-14)
    fn, ft, _, _ = ref.contact(nn, hh, np.zeros(3), LUB_COEFFS[3], LUB_COEFFS[4], LUB_COEFFS[5])
    assert_vec(out["f"][0], lub["f"] + fn + ft)
    assert_vec(out["torque"][0], lub["ti"])
    assert_vec(out["torque"][1], lub["tj"])


@pytest.mark.parametrize("beta", RATIOS)
@pytest.mark.parametrize("h", [H_MAX * (1 + 1e-9), 0.051, 0.1])
def test_nothing_at_or_beyond_h_max(beta, h):
    ai, aj = 0.5, 0.5 * beta
    n, vi, vj, wi, wj = case(11)
    out = two_spheres(ai, aj, n, h, vi, vj, wi, wj)
    assert np.abs(out["f"]).max() == 0.0
    assert np.abs(out["torque"]).max() == 0.0


def test_just_inside_h_max_it_acts():
    ai, aj, h = 0.5, 0.7, H_MAX * (1 - 1e-6)
    n, vi, vj, wi, wj = case(12)
    out = two_spheres(ai, aj, n, h, vi, vj, wi, wj)
    want = expected(out, ai, aj, vi, vj, wi, wj)
    assert np.abs(want["f"]).max() > 0
    assert_vec(out["f"][0], want["f"])


@pytest.mark.parametrize("beta", RATIOS)
@pytest.mark.parametrize("h", [2e-3, 1e-2, 4e-2])
def test_rigidly_rotating_pair_feels_only_order_h_shear(beta, h):
    ai, aj = 0.5, 0.5 * beta
    rng = np.random.default_rng(13)
    n = ref.random_unit(rng)
    W = np.cross(n, ref.random_unit(rng))
    W *= 0.3 / np.linalg.norm(W)        # rotation perpendicular to n
    r = ai + aj + h
    vi = np.cross(W, r * n)              # v_i - v_j = W x r_ij, v_j = 0
    rigid = two_spheres(ai, aj, n, h, vi=vi, wi=W, wj=W)
    sliding = two_spheres(ai, aj, n, h, vi=vi)   # same translation, no spin
    want = expected(rigid, ai, aj, vi, np.zeros(3), W, W)
    assert_vec(rigid["f"][0], want["f"], rtol=1e-7)
    ratio = np.linalg.norm(rigid["f"][0]) / np.linalg.norm(sliding["f"][0])
    # the surface slip is h W x n instead of r W x n
    assert ratio == pytest.approx(h / r, rel=1e-6)
    assert ratio < 0.05
    # and no pump couple (w_i = w_j)
    assert_vec(rigid["torque"][0], want["ti"], rtol=1e-7)
    assert_vec(rigid["torque"][1], want["tj"], rtol=1e-7)


@pytest.mark.parametrize("h", [1e-5, 1e-4, 1e-3])
def test_squeeze_of_equal_spheres_approaches_reynolds(h):
    a, V = 0.5, 0.1
    coeffs = (ETA, 1e-7, H_MAX) + LUB_COEFFS[3:]
    n = ref.random_unit(np.random.default_rng(14))
    out = two_spheres(a, a, n, h, vi=-V * n, coeffs=coeffs)
    ratio = np.dot(out["f"][0], n) / ref.reynolds(ETA, a, V, h)
    xi = h / a
    # next term of the series: (9/40) L / (1/(4 xi)) = (9/10) xi ln(1/xi)
    assert ratio - 1 == pytest.approx(0.9 * xi * math.log(1 / xi), rel=0.02)
    assert abs(ratio - 1) < 0.02


@pytest.mark.parametrize("newton", ["on", "off"])
def test_virial_of_one_pair(newton):
    # pressure tensor (virial part) = r_ij (x) F_i / V, LAMMPS's component order
    # xx yy zz xy xz yz with xy = del_x F_y (the tensor of non-central forces
    # is not symmetric)
    ai, aj, h = 0.5, 0.7, 3e-3
    n, vi, vj, wi, wj = case(15)
    xi = XJ + (ai + aj + h) * n
    spheres = [dict(x=xi, d=2 * ai, v=vi, w=wi), dict(x=XJ, d=2 * aj, v=vj, w=wj)]
    lmp = new_lammps()
    place_spheres(lmp, spheres, pair_coeff=coeff_line(LUB_COEFFS), newton=newton,
                  extra=["compute p all pressure NULL virial",
                         "thermo_style custom step c_p[1] c_p[2] c_p[3] c_p[4] c_p[5] c_p[6]"])
    lmp.command("run 0")
    p = np.array(lmp.numpy.extract_compute("p", 0, 1)[:6], dtype=float)
    x, f = per_atom(lmp, "x"), per_atom(lmp, "f")
    volume = 20.0**3
    lmp.close()
    d = x[0] - x[1]
    want = np.array([d[0] * f[0][0], d[1] * f[0][1], d[2] * f[0][2],
                     d[0] * f[0][1], d[0] * f[0][2], d[1] * f[0][2]]) / volume
    assert np.abs(want[3] - d[1] * f[0][0] / volume) > 1e-3 * np.abs(want).max()
    np.testing.assert_allclose(p, want, rtol=1e-10, atol=1e-14 * np.abs(want).max())


def test_restart_keeps_the_series_pump_and_gap_scale(tmp_path):
    # read_restart restores the style with its settings: the forces after it
    # are those of series paper, pump kim/karrila and gap_scale diameter (at
    # this gap, between h_min and h_min d_ij = 1.17 h_min), not the defaults
    ai, aj, h = 0.5, 0.7, 1.1e-3
    n, vi, vj, wi, wj = case(9)
    xi = XJ + (ai + aj + h) * np.asarray(n)
    spheres = [dict(x=xi, d=2 * ai, v=vi, w=wi), dict(x=XJ, d=2 * aj, v=vj, w=wj)]
    forms = "pair_style lubcontact series paper pump kim/karrila"
    style = forms + " gap_scale diameter"
    path = str(tmp_path / "pair.restart")
    lmp = new_lammps()
    place_spheres(lmp, spheres, pair_style=style, pair_coeff=coeff_line(LUB_COEFFS))
    lmp.command("run 0")
    before = {q: per_atom(lmp, q) for q in ("f", "torque")}
    lmp.command(f"write_restart {path}")
    lmp.close()
    lmp = new_lammps()
    lmp.commands_list([f"read_restart {path}", "neighbor 0.3 bin", "run 0"])
    after = {q: per_atom(lmp, q) for q in ("f", "torque")}
    lmp.close()
    for q in before:
        np.testing.assert_array_equal(after[q], before[q])
    defaults = two_spheres(ai, aj, n, h, vi, vj, wi, wj)
    assert np.abs(defaults["f"] - before["f"]).max() > 1e-5 * np.abs(before["f"]).max()
    assert np.abs(defaults["torque"] - before["torque"]).max() > 1e-3 * np.abs(before["torque"]).max()
    absolute = two_spheres(ai, aj, n, h, vi, vj, wi, wj, style=forms)
    assert np.abs(absolute["f"] - before["f"]).max() > 1e-2 * np.abs(before["f"]).max()


def test_legacy_spin_offset_warns_and_offsets_the_spins(tmp_path):
    # in a sheared box the shear lubrication sees both spins offset by
    # 0.5 h_rate[5] (1 - 1/L_y) about z; at rest nothing changes
    ai, aj, h = 0.5, 0.7, 2e-3
    n, vi, vj, wi, wj = case(12)
    xi = XJ + (ai + aj + h) * np.asarray(n)
    spheres = [dict(x=xi, d=2 * ai, v=vi, w=wi), dict(x=XJ, d=2 * aj, v=vj, w=wj)]
    gdot, L = 0.01, 20.0
    shear = ["change_box all triclinic", "fix nve all nve/sphere",
             f"fix shear all deform 1 xy erate {gdot} remap v"]
    forces = {}
    for legacy in ("no", "yes"):
        lmp = new_lammps()
        place_spheres(lmp, spheres, pair_style=f"pair_style lubcontact legacy_spin_offset {legacy}",
                      pair_coeff=coeff_line(LUB_COEFFS), extra=shear)
        lmp.command("run 0 start 0 stop 100")    # (fix deform's rate needs the run's length)
        forces[legacy] = per_atom(lmp, "f")[0]
        lmp.close()
    offset = np.array([0.0, 0.0, 0.5 * gdot * L * (1 - 1 / L)])
    nn, r, hh = ref.geometry(xi, XJ, ai, aj)
    want = ref.lubrication(nn, hh, vi, vj, np.add(wi, offset), np.add(wj, offset), ai, aj,
                           ETA, H_MIN, H_MAX)
    plain = ref.lubrication(nn, hh, vi, vj, wi, wj, ai, aj, ETA, H_MIN, H_MAX)
    assert_vec(forces["yes"], want["fn"] + want["ft"])
    assert_vec(forces["no"], plain["f"])
    rc, screen, _ = run_deck(sphere_commands(spheres, pair_style="pair_style lubcontact "
                                             "legacy_spin_offset yes") + ["run 0"], tmp_path)
    assert rc == 0, screen[-1500:]
    assert "legacy_spin_offset yes reproduces a defect" in screen
