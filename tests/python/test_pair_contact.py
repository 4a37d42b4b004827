"""Frictional contact of two explicitly placed spheres (docs/physics.rst,
section Contact), with the lubrication switched off so the checks are clean:

    delta = -h > 0:  F^n = k_n delta n,   F^t = -k_t u,   |F^t| <= mu_p |F^n|
    u accumulates dv_t dt each step (not while LAMMPS sets up a run), stays in
    the tangent plane, is rescaled to |u| = mu_p k_n delta / k_t while sliding,
    and is cleared when the contact breaks.
    T_i = -a_i n x F^t,   T_j = -a_j n x F^t
with dv_t = (I - nn)(v_i - v_j) - (a_i w_i + a_j w_j) x n.

Runs without an integrator keep positions and velocities fixed, so the history
after M steps is exactly M dv_t dt.  The last test compares a whole oblique
collision under fix nve/sphere with LAMMPS's own gran/hooke/history.
"""

import math

import numpy as np
import pytest

import reference as ref
from conftest import coeff_line, new_lammps, per_atom, place_spheres

KN, MU = 20000.0, 0.2
KT = 2.0 / 7.0 * KN
COEFFS = (0.0, 1e-3, 0.05, KN, KT, MU, 0.0)
DT = 1e-3
STYLE = "pair_style lubcontact lubrication none"
XJ = np.array([-0.2, 0.15, 0.4])


def contact_pair(ai, aj, n, delta, vi=(0, 0, 0), vj=(0, 0, 0), wi=(0, 0, 0), wj=(0, 0, 0),
                 coeffs=COEFFS, swap=False):
    """A Python instance with sphere i (atom 1 unless swap) and sphere j."""
    xi = XJ + (ai + aj - delta) * np.asarray(n)
    spheres = [dict(x=xi, d=2 * ai, v=vi, w=wi), dict(x=XJ, d=2 * aj, v=vj, w=wj)]
    if swap:
        spheres = spheres[::-1]
    lmp = new_lammps()
    place_spheres(lmp, spheres, pair_style=STYLE, pair_coeff=coeff_line(coeffs),
                  extra=[f"timestep {DT}", "thermo_modify norm no"])
    return lmp


def state(lmp, swap=False):
    out = {q: per_atom(lmp, q) for q in ("f", "torque", "x")}
    if swap:
        out = {q: a[::-1].copy() for q, a in out.items()}
    return out


def tangential(f, n):
    return f - np.dot(f, n) * n


def sliding_case(seed, ai, aj):
    """A normal, velocities with a normal part (which must not enter the
    history) and spins; returns n and dv_t of the reference."""
    rng = np.random.default_rng(seed)
    n = ref.random_unit(rng)
    vi, vj, wi, wj = 0.01 * rng.normal(size=(4, 3))
    vi = vi + 0.02 * n
    dvt = ref.surface_velocity(n, vi, vj, wi, wj, ai, aj)
    dvt -= np.dot(dvt, n) * n
    return n, vi, vj, wi, wj, dvt


def close(a, b, rtol=1e-9, scale=None):
    scale = np.abs(b).max() if scale is None else scale
    np.testing.assert_allclose(a, b, rtol=rtol, atol=rtol * scale)


# ---------------------------------------------------------------------------


@pytest.mark.parametrize("beta", [1.0, 1.4])
@pytest.mark.parametrize("delta", [1e-6, 1e-3, 0.04])
def test_normal_spring(beta, delta):
    ai, aj = 0.5, 0.5 * beta
    n = ref.random_unit(np.random.default_rng(20))
    lmp = contact_pair(ai, aj, n, delta)
    lmp.command("run 0")
    out = state(lmp)
    energy = lmp.get_thermo("pe")
    lmp.close()
    nn, r, h = ref.geometry(out["x"][0], out["x"][1], ai, aj)
    assert h == pytest.approx(-delta, rel=1e-9, abs=1e-14)
    close(out["f"][0], KN * -h * nn)
    assert np.array_equal(out["f"][1], -out["f"][0])
    assert np.abs(out["torque"]).max() == 0.0
    # contact energy 1/2 k_n delta^2 (no history yet)
    assert energy == pytest.approx(0.5 * KN * h * h, rel=1e-9)


@pytest.mark.parametrize("beta", [1.0, 1.4])
def test_tangential_spring_grows_linearly_without_setup_increments(beta):
    ai, aj, delta = 0.5, 0.5 * beta, 1e-3
    n, vi, vj, wi, wj, dvt = sliding_case(21, ai, aj)
    lmp = contact_pair(ai, aj, n, delta, vi, vj, wi, wj, coeffs=COEFFS[:5] + (1.0, 0.0))
    steps_done = 0
    for steps in (0, 0, 1, 4, 10):
        lmp.command(f"run {steps}")
        steps_done += steps
        out = state(lmp)
        nn, r, h = ref.geometry(out["x"][0], out["x"][1], ai, aj)
        u = steps_done * DT * dvt
        ft = -KT * u
        assert np.linalg.norm(ft) < 1.0 * KN * delta     # sticking all along
        close(out["f"][0], KN * delta * nn + ft, rtol=1e-8, scale=KN * delta)
        close(tangential(out["f"][0], nn), ft, rtol=1e-8,
              scale=max(np.abs(ft).max(), 1e-3 * KT * DT * np.abs(dvt).max()))
        assert np.array_equal(out["f"][1], -out["f"][0])
        # lever arms of the contact point
        tscale = max(np.abs(ft).max() * aj, 1e-300)
        close(out["torque"][0], -ai * np.cross(nn, ft), rtol=1e-8, scale=tscale)
        close(out["torque"][1], -aj * np.cross(nn, ft), rtol=1e-8, scale=tscale)
        # stored elastic energy
        assert lmp.get_thermo("pe") == pytest.approx(
            0.5 * KN * delta**2 + 0.5 * KT * np.dot(u, u), rel=1e-8)
    assert steps_done == 15
    lmp.close()


def test_history_uses_the_current_timestep():
    ai, aj, delta = 0.5, 0.5, 1e-3
    n, vi, vj, wi, wj, dvt = sliding_case(22, ai, aj)
    lmp = contact_pair(ai, aj, n, delta, vi, vj, wi, wj, coeffs=COEFFS[:5] + (1.0, 0.0))
    lmp.command("run 5")
    lmp.command(f"timestep {3 * DT}")
    lmp.command("run 5")
    out = state(lmp)
    lmp.close()
    ft = -KT * (5 * DT + 5 * 3 * DT) * dvt
    close(tangential(out["f"][0], n), ft, rtol=1e-7)


@pytest.mark.parametrize("beta", [1.0, 1.4])
def test_coulomb_sliding_rescales_the_history(beta):
    ai, aj, delta = 0.5, 0.5 * beta, 1e-3
    rng = np.random.default_rng(23)
    n = ref.random_unit(rng)
    t = np.cross(n, ref.random_unit(rng))
    t /= np.linalg.norm(t)
    vslip = 0.05
    cap = MU * KN * delta                      # 4
    per_step = KT * vslip * DT                 # 0.2857: the cap binds after 14 steps
    lmp = contact_pair(ai, aj, n, delta, vi=vslip * t)
    lmp.command("run 10")
    ft = tangential(state(lmp)["f"][0], n)
    close(ft, -10 * per_step * t, rtol=1e-8)   # still sticking
    lmp.command("run 30")
    out = state(lmp)
    ft = tangential(out["f"][0], n)
    assert np.linalg.norm(ft) == pytest.approx(cap, rel=1e-9)
    close(ft, -cap * t, rtol=1e-8)
    close(out["torque"][0], -ai * np.cross(n, ft), rtol=1e-8)
    close(out["torque"][1], -aj * np.cross(n, ft), rtol=1e-8)
    # reverse the sliding: the spring unloads elastically from the cap at once,
    # which it only does if u was rescaled to |u| = mu k_n delta / k_t
    lmp.command(f"set atom 1 vx {-vslip * t[0]!r} vy {-vslip * t[1]!r} vz {-vslip * t[2]!r}")
    for k in (1, 4):
        lmp.command(f"run {k}")
    ft = tangential(state(lmp)["f"][0], n)
    close(ft, -(cap - 5 * per_step) * t, rtol=1e-8, scale=cap)
    lmp.close()


@pytest.mark.parametrize("where", ["inside_h_max", "beyond_the_list"])
def test_history_is_cleared_when_the_contact_breaks(where):
    ai, aj, delta = 0.5, 0.7, 1e-3
    n, vi, vj, wi, wj, dvt = sliding_case(24, ai, aj)
    lmp = contact_pair(ai, aj, n, delta, vi, vj, wi, wj, coeffs=COEFFS[:5] + (1.0, 0.0))
    lmp.command("run 20")
    touching = state(lmp)
    close(tangential(touching["f"][0], n), -KT * 20 * DT * dvt, rtol=1e-8)
    xi = touching["x"][0]
    gap = 0.02 if where == "inside_h_max" else 2.0
    apart = XJ + (ai + aj + gap) * n
    lmp.command("set atom 1 x {!r} y {!r} z {!r}".format(*apart))
    lmp.command("run 3")
    assert np.abs(state(lmp)["f"]).max() == 0.0
    lmp.command("set atom 1 x {!r} y {!r} z {!r}".format(*xi))
    lmp.command("run 3")
    out = state(lmp)
    lmp.close()
    # the tangential spring restarts from zero: 3 steps, not 26
    close(tangential(out["f"][0], n), -KT * 3 * DT * dvt, rtol=1e-7)


def test_contact_is_independent_of_which_atom_is_i():
    ai, aj, delta = 0.5, 0.7, 1e-3
    n, vi, vj, wi, wj, dvt = sliding_case(25, ai, aj)
    results = []
    for swap in (False, True):
        lmp = contact_pair(ai, aj, n, delta, vi, vj, wi, wj, swap=swap)
        lmp.command("run 30")
        results.append(state(lmp, swap=swap))
        lmp.close()
    for q in ("f", "torque"):
        close(results[1][q], results[0][q], rtol=1e-12)


def test_mu_zero_is_frictionless():
    ai, aj, delta = 0.5, 0.7, 1e-3
    n, vi, vj, wi, wj, dvt = sliding_case(26, ai, aj)
    lmp = contact_pair(ai, aj, n, delta, vi, vj, wi, wj, coeffs=COEFFS[:5] + (0.0, 0.0))
    lmp.command("run 10")
    out = state(lmp)
    lmp.close()
    close(out["f"][0], KN * delta * n, rtol=1e-9)
    assert np.abs(out["torque"]).max() == 0.0


# ---------------------------------------------------------------------------
# Independent check: LAMMPS's gran/hooke/history with zero damping is the same
# contact law.  It adds dv_t dt and then projects the history on the tangent
# plane (shrinking it by cos(dtheta) per step) where lubcontact rotates it
# keeping its length; with the normal turning by ~1e-5 rad per step below,
# that differs by ~1e-10 of u per step, far below the tolerance.
# ---------------------------------------------------------------------------


def collision(style, coeff, slip):
    """Sphere i hits sphere j at 0.1 along n with tangential velocity and spins
    scaled by slip."""
    n = np.array([0.6, 0.0, 0.8])
    spheres = [dict(x=(1.2 + 6e-4) * n, d=1.4, v=-0.1 * n + slip * np.array([0.0, 0.05, 0.0]),
                    w=slip * np.array([0.3, 0.0, 0.1])),
               dict(x=(0.0, 0.0, 0.0), d=1.0, w=slip * np.array([0.0, 0.2, 0.0]))]
    lmp = new_lammps()
    place_spheres(lmp, spheres, pair_style=style, pair_coeff=coeff,
                  extra=["timestep 1e-4", "fix 1 all nve/sphere"])
    samples = []
    for _ in range(30):
        lmp.command("run 10")
        samples.append({q: per_atom(lmp, q) for q in ("x", "v", "omega", "f", "torque")})
    lmp.close()
    return samples


@pytest.mark.parametrize("slip", [1.0, 0.03])
def test_oblique_collision_matches_gran_hooke_history(slip):
    mine = collision(STYLE, coeff_line(COEFFS), slip)
    stock = collision(f"pair_style gran/hooke/history {KN!r} {KT!r} 0 0 {MU!r} 0", "pair_coeff * *",
                      slip)
    in_contact = sliding = sticking = 0
    for a, b in zip(mine, stock):
        for q in a:
            scale = max(np.abs(np.array([s[q] for s in stock])).max(), 1e-300)
            np.testing.assert_allclose(a[q], b[q], rtol=1e-8, atol=1e-8 * scale)
        f = b["f"][0]
        if np.abs(f).max() > 0:
            in_contact += 1
            n = b["x"][0] - b["x"][1]
            n /= np.linalg.norm(n)
            ratio = np.linalg.norm(tangential(f, n)) / (MU * np.dot(f, n))
            sliding += ratio > 1 - 1e-9
            sticking += ratio < 1 - 1e-3
    # the scenarios exercise both regimes and end with the spheres apart
    assert in_contact >= 5
    if slip == 1.0:
        assert sliding == in_contact
    else:
        assert sticking >= in_contact // 2
    assert np.abs(stock[-1]["f"]).max() == 0.0


def rotation_matrix(axis, angle):
    axis = np.asarray(axis, float) / np.linalg.norm(axis)
    K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + math.sin(angle) * K + (1 - math.cos(angle)) * K @ K


@pytest.mark.parametrize("angle", [0.05, 0.3])
def test_history_is_rotated_into_the_new_tangent_plane_keeping_its_length(angle):
    # build up u by sliding, stop, turn the pair about j by 'angle' (about an
    # axis that is neither n nor along u), take one step: u is rotated into
    # the new tangent plane with its length kept, u' = |u| P u / |P u|
    # (gran/hooke/history would project it: |u'| = |P u| < |u|)
    ai, aj, delta = 0.5, 0.7, 1e-3
    rng = np.random.default_rng(27)
    n = ref.random_unit(rng)
    t = np.cross(n, ref.random_unit(rng))
    t /= np.linalg.norm(t)
    lmp = contact_pair(ai, aj, n, delta, vi=0.02 * t, coeffs=COEFFS[:5] + (1.0, 0.0))
    lmp.command("run 10")
    u = 10 * DT * 0.02 * t
    close(tangential(state(lmp)["f"][0], n), -KT * u, rtol=1e-8)
    axis = np.cross(n, t) + 0.5 * t
    n2 = rotation_matrix(axis, angle) @ n
    xi = XJ + (ai + aj - delta) * n2
    lmp.command("set atom 1 vx 0.0 vy 0.0 vz 0.0")
    lmp.command("set atom 1 x {!r} y {!r} z {!r}".format(*xi))
    lmp.command("run 1")
    out = state(lmp)
    lmp.close()
    nn, r, h = ref.geometry(out["x"][0], out["x"][1], ai, aj)
    pu = u - np.dot(u, nn) * nn
    u_rotated = np.linalg.norm(u) * pu / np.linalg.norm(pu)
    close(out["f"][0], KN * delta * nn - KT * u_rotated, rtol=1e-7, scale=KT * np.linalg.norm(u))
    assert np.linalg.norm(tangential(out["f"][0], nn)) == pytest.approx(KT * np.linalg.norm(u),
                                                                          rel=1e-7)
    assert np.linalg.norm(pu) < (1 - 1e-4) * np.linalg.norm(u)   # projection would differ
