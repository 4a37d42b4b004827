"""Documented pair-style features around the force law (docs/pair_lubcontact.rst):
mixing of unset type pairs, fix adapt through extract(), parameter files found
through LAMMPS_POTENTIALS, per-atom energy and
virial, and the 'force' and 'eng' values of compute pair/local."""

import math
import os
import re

import numpy as np
import pytest

import reference as ref
from conftest import (POTENTIALS, coeff_line, new_lammps, per_atom, place_spheres, run_deck,
                      sphere_commands)

DT = 1e-3
XJ = np.array([0.2, -0.1, 0.05])
C11 = (0.1, 1e-3, 0.04, 20000.0, 6000.0, 0.2, 1e-4)
C22 = (0.3, 3e-3, 0.06, 45000.0, 8000.0, 0.6, 4e-4)


def mixed(c1, c2):
    """Arithmetic means for eta, h_min, h_max, mu_p; geometric for k_n, k_t, k_rep."""
    arith = lambda a, b: 0.5 * (a + b)    # noqa: E731
    geom = lambda a, b: math.sqrt(a * b)   # noqa: E731
    rules = [arith, arith, arith, geom, geom, arith, geom]
    return tuple(rule(a, b) for rule, a, b in zip(rules, c1, c2))


def unequal_pair(h, seed=50):
    rng = np.random.default_rng(seed)
    n = ref.random_unit(rng)
    vi, vj, wi, wj = 0.05 * rng.normal(size=(4, 3))
    ai, aj = 0.5, 0.7
    spheres = [dict(x=XJ + (ai + aj + h) * n, d=2 * ai, v=vi, w=wi, type=1),
               dict(x=XJ, d=2 * aj, v=vj, w=wj, type=2)]
    return spheres, (n, vi, vj, wi, wj, ai, aj)


def run_pair(spheres, pair_coeff, steps=0, extra=(), ntypes=2):
    lmp = new_lammps()
    place_spheres(lmp, spheres, ntypes=ntypes, pair_coeff=pair_coeff,
                  extra=[f"timestep {DT}"] + list(extra))
    lmp.command(f"run {steps}")
    return lmp


@pytest.mark.parametrize("h", [-3e-4, 2e-3, 0.045])
def test_unset_type_pairs_are_mixed(h):
    spheres, (n, vi, vj, wi, wj, ai, aj) = unequal_pair(h)
    pure = [coeff_line(C11, "1 1"), coeff_line(C22, "2 2")]
    c12 = mixed(C11, C22)
    lmp = run_pair(spheres, pure, steps=5)
    got = {q: per_atom(lmp, q) for q in ("f", "torque", "x")}
    lmp.close()
    lmp = run_pair(spheres, pure + [coeff_line(c12, "1 2")], steps=5)
    explicit = {q: per_atom(lmp, q) for q in ("f", "torque")}
    lmp.close()
    for q in ("f", "torque"):
        np.testing.assert_allclose(got[q], explicit[q], rtol=1e-13,
                                   atol=1e-15 * np.abs(explicit[q]).max())
    if h > 0:
        # and it is the lubrication + repulsion of the mixed coefficients
        nn, r, hh = ref.geometry(got["x"][0], got["x"][1], ai, aj)
        lub = ref.lubrication(nn, hh, vi, vj, wi, wj, ai, aj, *c12[:3])
        rep = ref.repulsion(nn, hh, c12[6], c12[1], c12[2])
        np.testing.assert_allclose(got["f"][0], lub["f"] + rep, rtol=1e-9)
    # h_max mixed to 0.05: a gap of 0.045 interacts although 0.045 > h_max(1,1)
    assert np.abs(got["f"]).max() > 0


def test_fix_adapt_changes_k_n():
    spheres = [dict(x=(0.0, 0.0, 0.0), d=1.0), dict(x=(0.999, 0.0, 0.0), d=1.0)]
    coeffs = (0.0, 1e-3, 0.05, 20000.0, 6000.0, 0.2, 0.0)
    lmp = run_pair(spheres, coeff_line(coeffs), ntypes=1,
                   extra=["variable kn equal 35000.0",
                          "fix ad all adapt 1 pair lubcontact k_n * * v_kn reset no"],
                   steps=1)
    f = per_atom(lmp, "f")
    lmp.close()
    assert f[1][0] == pytest.approx(35000.0 * 1e-3, rel=1e-9)


def test_fix_adapt_of_a_pure_pair_carries_into_the_mixed_pair():
    spheres, _ = unequal_pair(-2e-4)
    pure = [coeff_line(C11, "1 1"), coeff_line(C22, "2 2")]
    kn11 = 5000.0
    lmp = run_pair(spheres, pure,
                   extra=[f"variable kn equal {kn11!r}",
                          "fix ad all adapt 1 pair lubcontact k_n 1 1 v_kn reset no"],
                   steps=1)
    adapted = per_atom(lmp, "f")
    lmp.close()
    c11 = C11[:3] + (kn11,) + C11[4:]
    lmp = run_pair(spheres, [coeff_line(c11, "1 1"), coeff_line(C22, "2 2")], steps=1)
    explicit = per_atom(lmp, "f")
    lmp.close()
    np.testing.assert_allclose(adapted, explicit, rtol=1e-12)


@pytest.mark.parametrize("name,value", [("eta", 0.2), ("h_min", 2e-3), ("h_max", 0.04),
                                        ("k_n", 3e4), ("k_t", 1e3), ("mu_p", 0.5),
                                        ("k_rep", 1e-4)])
def test_fix_adapt_reaches_every_coefficient_but_h_max(tmp_path, name, value):
    # h_max sets the neighbour cut-off at run set-up: extract() does not hand it out
    spheres = [dict(x=(0.0, 0.0, 0.0), d=1.0), dict(x=(0.999, 0.0, 0.0), d=1.0)]
    deck = sphere_commands(spheres, extra=[f"variable c equal {value!r}",
                                           f"fix ad all adapt 1 pair lubcontact {name} * * v_c",
                                           "run 1"])
    rc, screen, _ = run_deck(deck, tmp_path)
    if name == "h_max":
        errors = [line for line in screen.splitlines() if line.startswith("ERROR")]
        assert rc != 0 and errors, screen[-1500:]
        assert "Fix adapt pair style" in errors[0] and "not supported" in errors[0], errors[0]
    else:
        assert rc == 0 and "ERROR" not in screen, screen[-1500:]


def set_line(name="base", file="ness_sun.lubcontact"):
    return sphere_commands(SPHERES_APART, pair_coeff=f"pair_coeff * * {file} {name}") + ["run 0"]


SPHERES_APART = [dict(x=(0.0, 0.0, 0.0), d=1.0), dict(x=(1.01, 0.0, 0.0), d=1.0)]


@pytest.mark.parametrize("dirs,file", [
    ("{p}", "ness_sun.lubcontact"),
    ("/nonexistent:{p}/", "ness_sun.lubcontact"),
    ("{p}", "not/here/ness_sun.lubcontact"),    # by its name, as LAMMPS looks
])
def test_parameter_file_is_found_through_lammps_potentials(tmp_path, monkeypatch, dirs, file):
    # run where the file is not: the package looks in LAMMPS_POTENTIALS itself
    monkeypatch.setenv("LAMMPS_POTENTIALS", dirs.format(p=POTENTIALS))
    rc, screen, log = run_deck(set_line(file=file), tmp_path)
    assert rc == 0 and "ERROR" not in screen, screen[-1500:]
    path = os.path.join(POTENTIALS, "ness_sun.lubcontact")
    assert re.search(r"pair lubcontact: parameter set base from (\S+) line \d+", log).group(1) \
        in (path, path.replace("potentials/", "potentials//"))


def test_parameter_file_as_given_comes_before_lammps_potentials(tmp_path, monkeypatch):
    monkeypatch.setenv("LAMMPS_POTENTIALS", POTENTIALS)
    (tmp_path / "ness_sun.lubcontact").write_text(
        "# UNITS: lj\nbase 0.1 0.001 0.05 20000.0 5714.285714 0.2 0.0\n")
    rc, screen, log = run_deck(set_line(), tmp_path)
    assert rc == 0, screen[-1500:]
    assert "pair lubcontact: parameter set base from ness_sun.lubcontact line 2" in log


def test_parameter_file_not_found_names_where_it_looked(tmp_path, monkeypatch):
    monkeypatch.setenv("LAMMPS_POTENTIALS", f"/nonexistent:{POTENTIALS}")
    rc, screen, log = run_deck(set_line(file="some/nosuch.lubcontact"), tmp_path)
    assert rc != 0
    error = [line for line in screen.splitlines() if line.startswith("ERROR")][0]
    assert ("cannot find parameter file some/nosuch.lubcontact (looked for as given, then as "
            "nosuch.lubcontact in LAMMPS_POTENTIALS: /nonexistent/nosuch.lubcontact "
            f"{POTENTIALS}/nosuch.lubcontact)") in error, error


def test_per_atom_energy_and_virial_add_up():
    # a chain 1 - 2 - 3: sphere 2 (j of the pair above) touches both others
    spheres, (n, *_) = unequal_pair(-3e-4)
    spheres.append(dict(x=XJ - 1.199 * n, d=1.0, v=(0.01, 0.0, 0.02), type=1))
    extra = ["compute pea all pe/atom", "compute sa all stress/atom NULL virial",
             "compute epa all reduce sum c_pea",
             "compute ssum all reduce sum c_sa[1] c_sa[2] c_sa[3] c_sa[4] c_sa[5] c_sa[6]",
             "compute p all pressure NULL virial",
             "thermo_style custom step pe c_epa c_ssum[1] c_p[1]",
             "thermo_modify norm no"]
    lmp = run_pair(spheres, [coeff_line(C11, "1 1"), coeff_line(C22, "2 2")], steps=10,
                   extra=extra)
    pe = lmp.get_thermo("pe")
    epa = lmp.numpy.extract_compute("epa", 0, 0)
    peratom = np.array(lmp.numpy.extract_compute("pea", 1, 1)[:3], dtype=float)
    sa = np.array(lmp.numpy.extract_compute("sa", 1, 2)[:3], dtype=float)
    p = np.array(lmp.numpy.extract_compute("p", 0, 1)[:6], dtype=float)
    order = np.argsort(np.array(lmp.numpy.extract_atom("id")[:3]))
    lmp.close()
    peratom, sa = peratom[order], sa[order]
    assert pe > 0
    assert epa == pytest.approx(pe, rel=1e-12)
    # each contact's energy goes half to each of its spheres
    assert peratom[0] > 0 and peratom[2] > 0
    assert peratom[1] == pytest.approx(peratom[0] + peratom[2], rel=1e-12)
    # sum of per-atom stress = -(virial pressure) * volume
    np.testing.assert_allclose(-sa.sum(axis=0) / 20.0**3, p, rtol=1e-10,
                               atol=1e-14 * np.abs(p).max())


def test_pair_local_force_and_energy():
    spheres, (n, vi, vj, wi, wj, ai, aj) = unequal_pair(-2e-4, seed=51)
    kn, kt = C11[3], C11[4]
    lmp = run_pair(spheres, coeff_line(C11), steps=7,
                   extra=["compute pl all pair/local dist eng force fx fy fz p1 p3 p5 p4",
                          "thermo_modify norm no"])
    row = np.array(lmp.numpy.extract_compute("pl", 2, 2), dtype=float).reshape(-1, 10)[0]
    x = per_atom(lmp, "x")
    pe = lmp.get_thermo("pe")
    lmp.close()
    dist, eng, force, fx, fy, fz, p1, p3, p5, p4 = row
    nn, r, h = ref.geometry(x[0], x[1], ai, aj)
    assert dist == pytest.approx(r, rel=1e-12)
    # force: the signed normal force, squeeze + contact + repulsion
    assert force == pytest.approx(p1 + p3 + p5, rel=1e-12)
    assert p3 == pytest.approx(kn * -h, rel=1e-9) and p5 > 0
    # fx fy fz: that force along the line of centres (either orientation)
    fvec = np.array([fx, fy, fz])
    assert abs(abs(np.dot(fvec, nn)) - force) <= 1e-10 * abs(force)
    assert np.linalg.norm(np.cross(fvec, nn)) <= 1e-10 * abs(force)
    # eng: contact spring energy 1/2 k_n delta^2 + 1/2 k_t |u|^2, with
    # k_t |u| = p4 while sticking; the only pair, so also the total energy
    assert p4 > 0
    assert eng == pytest.approx(0.5 * kn * h * h + 0.5 * p4 * p4 / kt, rel=1e-9)
    assert eng == pytest.approx(pe, rel=1e-12)
