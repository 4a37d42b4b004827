"""Short-range repulsion (docs/physics.rst, section Repulsion):

    F^r_i = k (1/h_eff)^(5/4) n   for h < h_max,   h_eff = max(h, h_min),
    F^r_j = -F^r_i, no torque; it adds to lubrication and contact.
"""

import numpy as np
import pytest

import reference as ref
from conftest import coeff_line, new_lammps, per_atom, place_spheres

K_REP, H_MIN, H_MAX = 2e-3, 1e-3, 0.05
COEFFS = (0.0, H_MIN, H_MAX, 20000.0, 20000.0 * 2 / 7, 0.2, K_REP)
XJ = np.array([0.05, 0.3, -0.2])


def run0(ai, aj, n, h, coeffs=COEFFS, style="pair_style lubcontact lubrication none", **vel):
    xi = XJ + (ai + aj + h) * n
    spheres = [dict(x=xi, d=2 * ai, v=vel.get("vi", (0, 0, 0)), w=vel.get("wi", (0, 0, 0))),
               dict(x=XJ, d=2 * aj, v=vel.get("vj", (0, 0, 0)), w=vel.get("wj", (0, 0, 0)))]
    lmp = new_lammps()
    place_spheres(lmp, spheres, pair_style=style, pair_coeff=coeff_line(coeffs))
    lmp.command("run 0")
    out = {q: per_atom(lmp, q) for q in ("f", "torque", "x")}
    lmp.close()
    out["n"], out["r"], out["h"] = ref.geometry(out["x"][0], out["x"][1], ai, aj)
    return out


@pytest.mark.parametrize("beta", [1.0, 1.4])
@pytest.mark.parametrize("h", [1e-3, 2e-3, 1e-2, 3e-2, 0.0499])
def test_repulsion_power_law(beta, h):
    ai, aj = 0.5, 0.5 * beta
    n = ref.random_unit(np.random.default_rng(30))
    out = run0(ai, aj, n, h)
    want = K_REP * out["h"]**-1.25 * out["n"]
    np.testing.assert_allclose(out["f"][0], want, rtol=1e-9)
    assert np.array_equal(out["f"][1], -out["f"][0])
    assert np.abs(out["torque"]).max() == 0.0


def test_repulsion_exponent_is_five_quarters():
    n = np.array([1.0, 0.0, 0.0])
    f1 = run0(0.5, 0.5, n, 2e-3)["f"][0][0]
    f2 = run0(0.5, 0.5, n, 2e-2)["f"][0][0]
    assert np.log(f1 / f2) / np.log(10.0) == pytest.approx(1.25, rel=1e-8)


@pytest.mark.parametrize("h", [5e-4, 1e-4, 1e-6])
def test_repulsion_is_regularised_below_h_min(h):
    n = ref.random_unit(np.random.default_rng(31))
    out = run0(0.5, 0.7, n, h)
    np.testing.assert_allclose(out["f"][0], K_REP * H_MIN**-1.25 * out["n"], rtol=1e-12)


def test_repulsion_while_overlapping_is_that_at_h_min_plus_contact():
    n = ref.random_unit(np.random.default_rng(32))
    out = run0(0.5, 0.7, n, -3e-4)
    want = ref.repulsion(out["n"], out["h"], K_REP, H_MIN, H_MAX) + COEFFS[3] * -out["h"] * out["n"]
    np.testing.assert_allclose(want, (K_REP * H_MIN**-1.25 + 20000.0 * 3e-4) * out["n"], rtol=1e-6)
    np.testing.assert_allclose(out["f"][0], want, rtol=1e-9)


@pytest.mark.parametrize("h", [H_MAX * (1 + 1e-9), 0.06, 0.2])
def test_no_repulsion_at_or_beyond_h_max(h):
    out = run0(0.5, 0.7, ref.random_unit(np.random.default_rng(33)), h)
    assert np.abs(out["f"]).max() == 0.0


def test_zero_k_rep_means_no_repulsion():
    out = run0(0.5, 0.7, ref.random_unit(np.random.default_rng(34)), 2e-3,
               coeffs=COEFFS[:6] + (0.0,))
    assert np.abs(out["f"]).max() == 0.0


def test_repulsion_adds_to_lubrication():
    ai, aj, h = 0.5, 0.7, 4e-3
    rng = np.random.default_rng(35)
    n = ref.random_unit(rng)
    vi, vj, wi, wj = 0.1 * rng.normal(size=(4, 3))
    coeffs = (0.1,) + COEFFS[1:]
    out = run0(ai, aj, n, h, coeffs=coeffs, style="pair_style lubcontact", vi=vi, vj=vj, wi=wi,
               wj=wj)
    lub = ref.lubrication(out["n"], out["h"], vi, vj, wi, wj, ai, aj, 0.1, H_MIN, H_MAX)
    rep = ref.repulsion(out["n"], out["h"], K_REP, H_MIN, H_MAX)
    np.testing.assert_allclose(out["f"][0], lub["f"] + rep, rtol=1e-9)
    np.testing.assert_allclose(out["torque"][0], lub["ti"], rtol=1e-9)
    np.testing.assert_allclose(out["torque"][1], lub["tj"], rtol=1e-9)
