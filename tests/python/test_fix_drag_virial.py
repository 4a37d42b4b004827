"""The virial of fix lubcontact/drag under fix_modify virial yes, against
the moment of the drag about the box centre computed here from the box, the
positions, the velocities and the imposed flow: W = sum_i (x_i - x_c) F_i in
LAMMPS's Voigt order (xy = F_x r_y, xz = F_x r_z, yz = F_y r_z), as compute
pressure and compute stress/atom take it up (docs/physics.rst, "The drag's
stress")."""

import math
import os
import subprocess

import numpy as np
import pytest
from lammps import LMP_STYLE_ATOM, LMP_STYLE_GLOBAL, LMP_TYPE_ARRAY, LMP_TYPE_VECTOR

from conftest import (EXAMPLES, coeff_line, lammps_version, launcher, new_lammps, per_atom,
                      run_deck, subprocess_env)
from lubcontact import analysis

ETA = 0.1
# tilt rates of fix deform: the flow's gradient has every upper-triangular
# off-diagonal entry (G_xz also takes a part of G_xy through the yz tilt)
DEFORM = "xy erate 0.3 xz erate -0.2 yz erate 0.15 remap v"
VOIGT = [(0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)]    # (force, position) components


BOX_LO = np.array([-1.0, 2.0, 0.0])
BOX_H = np.array([[10.0, 1.5, -1.0], [0.0, 8.0, 0.5], [0.0, 0.0, 9.0]])    # xy 1.5 xz -1 yz 0.5


def spheres_in_a_sheared_box(n=16, seed=7, fix="eta 0.1", virial="yes", pair=False, vscale=1.0):
    """n <= 16 spheres with random velocities in a triclinic box that fix
    deform tilts, in pairs 0.02 apart (within pair lubcontact's range), the
    pairs at jittered places of a 2 x 2 x 2 lattice (so that they do not
    overlap); no integrator, so that positions and velocities stay as set and
    the drag is a function of them and the box only."""
    rng = np.random.default_rng(seed)
    H, lo = BOX_H, BOX_LO
    cmds = ["units lj", "atom_style sphere", "atom_modify map array", "boundary p p p",
            "comm_modify vel yes",
            f"region box prism {lo[0]} {lo[0] + H[0, 0]} {lo[1]} {lo[1] + H[1, 1]} {lo[2]} "
            f"{lo[2] + H[2, 2]} {H[0, 1]} {H[0, 2]} {H[1, 2]}",
            "create_box 1 box", "neighbor 0.3 bin", "timestep 0.001"]
    x = None
    for i in range(n):
        d = rng.uniform(0.6, 1.0)
        if i % 2 == 0:
            cell = np.array([(i // 2) % 2, (i // 4) % 2, (i // 8) % 2])
            x = lo + H @ (0.25 + 0.5 * cell + rng.uniform(-0.02, 0.02, size=3))
            d_first = d
        else:
            unit = rng.normal(size=3)
            x = x + (0.5 * (d + d_first) + 0.02) * unit / np.linalg.norm(unit)
        v, w = vscale * rng.normal(size=3), rng.normal(size=3)
        cmds += [f"create_atoms 1 single {x[0]!r} {x[1]!r} {x[2]!r} units box",
                 f"set atom {i + 1} diameter {d!r} density 1.0",
                 f"set atom {i + 1} vx {v[0]!r} vy {v[1]!r} vz {v[2]!r}",
                 f"set atom {i + 1} omega {w[0]!r} {w[1]!r} {w[2]!r}"]
    if pair:
        cmds += ["pair_style lubcontact", coeff_line()]
    cmds += [f"fix shear all deform 1 {DEFORM}", f"fix drag all lubcontact/drag {fix}",
             f"fix_modify drag virial {virial}",
             "compute p all pressure NULL virial",
             "compute sa all stress/atom NULL virial",
             "compute ssum all reduce sum " + " ".join(f"c_sa[{k}]" for k in range(1, 7)),
             "thermo_style custom step " + " ".join(f"c_p[{k}]" for k in range(1, 7)) + " "
             + " ".join(f"c_ssum[{k}]" for k in range(1, 7)),
             "thermo_modify norm no", "thermo 1"]
    return cmds


def box_of(lmp):
    """Box matrix H (columns the box vectors) and lower corner."""
    lo, hi, xy, yz, xz, _, _ = lmp.extract_box()
    H = np.array([[hi[0] - lo[0], xy, xz], [0.0, hi[1] - lo[1], yz], [0.0, 0.0, hi[2] - lo[2]]])
    return H, np.array(lo)


def expected_drag_and_virial(lmp, H, lo, origin):
    """Drag forces from the flow of fix deform's tilt rates, and their moment
    about the box centre, for the box H, lo the forces were taken in."""
    rates = dict(zip(("xy", "xz", "yz"), (0.3, -0.2, 0.15)))
    Hdot = np.zeros((3, 3))
    Hdot[0, 1] = rates["xy"] * H[1, 1]    # erate of a tilt: its rate is erate times the
    Hdot[0, 2] = rates["xz"] * H[2, 2]    # box length along the tilt's second index
    Hdot[1, 2] = rates["yz"] * H[2, 2]
    G = Hdot @ np.linalg.inv(H)
    centre = lo + 0.5 * H.sum(axis=1)
    x, v = per_atom(lmp, "x"), per_atom(lmp, "v")
    radius = per_atom(lmp, "radius")
    u = (x - (lo if origin == "lower" else centre)) @ G.T
    F = -6 * math.pi * ETA * radius[:, None] * (v - u)
    r = x - centre
    per_atom_w = np.array([[F[:, a] * r[:, b] for a, b in VOIGT]])[0].T
    return F, per_atom_w, G


def fix_drag(lmp):
    nlocal = lmp.extract_setting("nlocal")
    tag = np.array(lmp.numpy.extract_atom("id")[:nlocal])
    order = np.argsort(tag)
    drag = np.array(lmp.numpy.extract_fix("drag", LMP_STYLE_ATOM, LMP_TYPE_ARRAY)[:nlocal])
    stress = np.array(lmp.numpy.extract_compute("sa", LMP_STYLE_ATOM, LMP_TYPE_ARRAY)[:nlocal])
    return drag[order], stress[order]


def pressure(lmp, cid="p"):
    return np.array(lmp.numpy.extract_compute(cid, LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR)[:6])


@pytest.mark.parametrize("origin", ["lower", "center"])
def test_global_and_per_atom_virial_is_the_moment_about_the_box_centre(origin):
    lmp = new_lammps()
    lmp.commands_list(spheres_in_a_sheared_box(fix=f"eta 0.1 origin {origin}"))
    lmp.command("run 5")
    H, lo = box_of(lmp)    # the box of the next step's force pass (fix deform moves it after)
    lmp.command("run 1")
    F, w_atom, G = expected_drag_and_virial(lmp, H, lo, origin)
    drag, stress_atom = fix_drag(lmp)
    np.testing.assert_allclose(drag[:, :3], F, rtol=1e-10, atol=1e-13)
    W = w_atom.sum(axis=0)
    volume = np.linalg.det(H)
    assert np.abs(W).min() > 1e-3 * np.abs(W).max()    # every component is exercised
    # compute pressure (virial only; no pair style): W / V
    np.testing.assert_allclose(pressure(lmp) * volume, W, rtol=1e-10, atol=1e-12 * np.abs(W).max())
    # compute stress/atom: -W_i per atom, and its sum over the atoms -W
    np.testing.assert_allclose(stress_atom, -w_atom, rtol=1e-10, atol=1e-12 * np.abs(w_atom).max())
    np.testing.assert_allclose(stress_atom.sum(axis=0), -W, rtol=1e-10,
                               atol=1e-12 * np.abs(W).max())
    # the virial pairs with the box's gradient to the drag's power relative to
    # the flow at the box centre, sum F . (u(x) - u(x_c))
    g = np.array([G[a, b] for a, b in VOIGT])
    r = per_atom(lmp, "x") - (lo + 0.5 * H.sum(axis=1))
    assert g @ W == pytest.approx(np.sum(F * (r @ G.T)), rel=1e-10)
    lmp.close()


def test_atoms_not_yet_wrapped_count_at_their_image_in_the_box():
    """Between re-neighbourings LAMMPS leaves atoms that crossed a boundary
    outside the box; their term of the virial is that of their image inside
    (whole box vectors off), not of where LAMMPS holds them."""
    lmp = new_lammps()
    lmp.commands_list(spheres_in_a_sheared_box(vscale=20.0) + [
        "fix nve all nve/sphere", "neighbor 3.0 bin", "neigh_modify every 1000 delay 0 check no"])
    lmp.command("run 500")
    H_now, lo = box_of(lmp)
    Hdot = np.zeros((3, 3))
    Hdot[0, 1], Hdot[0, 2], Hdot[1, 2] = 0.3 * H_now[1, 1], -0.2 * H_now[2, 2], 0.15 * H_now[2, 2]
    H = H_now - 0.001 * Hdot    # the box of the last force pass (fix deform moved it after)
    drag, stress_atom = fix_drag(lmp)
    r = per_atom(lmp, "x") - (lo + 0.5 * H.sum(axis=1))
    shift = np.round(r @ np.linalg.inv(H).T)
    assert np.count_nonzero(np.any(shift != 0, axis=1)) >= 3    # some atoms are outside
    inside = r - shift @ H.T
    moment = lambda rr: np.array([drag[:, a] * rr[:, b] for a, b in VOIGT]).T  # noqa: E731
    W = moment(inside).sum(axis=0)
    lazy = moment(r).sum(axis=0)
    assert np.abs(W - lazy).max() > 1e-3 * np.abs(W).max()    # the two differ
    np.testing.assert_allclose(pressure(lmp) * np.linalg.det(H), W, rtol=1e-9,
                               atol=1e-11 * np.abs(W).max())
    np.testing.assert_allclose(stress_atom, -moment(inside), rtol=1e-9,
                               atol=1e-11 * np.abs(W).max())
    lmp.close()


def test_the_reference_point_is_the_box_centre_whatever_the_origin():
    """The two origins differ in the flow by a uniform velocity (so in the
    forces), not in where the moment is taken: both virials are the moment
    of their own forces about the centre, which differ by (sum F) there."""
    values = {}
    for origin in ("lower", "center"):
        lmp = new_lammps()
        lmp.commands_list(spheres_in_a_sheared_box(fix=f"eta 0.1 origin {origin}"))
        lmp.command("run 5")
        H, lo = box_of(lmp)
        lmp.command("run 1")
        drag, _ = fix_drag(lmp)
        r = per_atom(lmp, "x") - (lo + 0.5 * H.sum(axis=1))
        values[origin] = (pressure(lmp) * np.linalg.det(H),
                          np.array([np.sum(drag[:, a] * r[:, b]) for a, b in VOIGT]))
        lmp.close()
    for origin, (W, moment) in values.items():
        np.testing.assert_allclose(W, moment, rtol=1e-10, atol=1e-12 * np.abs(moment).max())
    assert np.abs(values["lower"][0] - values["center"][0]).max() > 1e-3


def test_default_is_no_virial_and_toggling_changes_pressure_by_the_fix_virial():
    """fix_modify virial: default no (compute pressure sees the pair only);
    yes adds exactly W_drag / V; no takes it off again."""
    lmp = new_lammps()
    cmds = spheres_in_a_sheared_box(pair=True)
    cmds.remove("fix_modify drag virial yes")
    lmp.commands_list(cmds + ["compute ppair all pressure NULL pair",
                              "compute pfix all pressure NULL fix",
                              "thermo_style custom step c_p[4] c_ppair[4] c_pfix[4]"])
    lmp.command("run 3")
    p_default, p_pair = pressure(lmp), pressure(lmp, "ppair")
    assert np.abs(p_pair).max() > 0.0    # the pair style contributes
    np.testing.assert_array_equal(p_default, p_pair)
    np.testing.assert_array_equal(pressure(lmp, "pfix"), np.zeros(6))
    lmp.command("fix_modify drag virial yes")
    lmp.command("run 5")
    H, lo = box_of(lmp)
    lmp.command("run 1")
    _, w_atom, _ = expected_drag_and_virial(lmp, H, lo, "lower")
    W = w_atom.sum(axis=0)
    volume = np.linalg.det(H)
    p_all, p_pair = pressure(lmp), pressure(lmp, "ppair")
    np.testing.assert_allclose(p_all - p_pair, W / volume, rtol=1e-9,
                               atol=1e-12 * np.abs(p_all).max())
    np.testing.assert_allclose(pressure(lmp, "pfix"), W / volume, rtol=1e-10,
                               atol=1e-12 * np.abs(W).max())
    lmp.command("fix_modify drag virial no")
    lmp.command("run 1")
    np.testing.assert_array_equal(pressure(lmp), pressure(lmp, "ppair"))
    lmp.close()


def test_the_virial_does_not_change_the_dynamics():
    """The same run with virial yes and no: the same positions and velocities."""
    states = []
    for virial in ("yes", "no"):
        lmp = new_lammps()
        lmp.commands_list(spheres_in_a_sheared_box(pair=True, virial=virial)
                          + ["fix nve all nve/sphere", "run 50"])
        states.append(np.hstack([per_atom(lmp, "x"), per_atom(lmp, "v"), per_atom(lmp, "omega")]))
        lmp.close()
    np.testing.assert_array_equal(states[0], states[1])


# ---- restart and fix_modify errors (LAMMPS's own handling) -----------------


def test_fix_modify_virial_is_not_in_the_restart_file(tmp_path):
    """As for every LAMMPS fix, fix_modify settings are not restored by
    read_restart: the fix defined again starts with virial no."""
    first = spheres_in_a_sheared_box(n=6) + ["run 3", "write_restart drag.restart"]
    rc, screen, _ = run_deck(first, tmp_path)
    assert rc == 0, screen[-1500:]
    again = ["read_restart drag.restart", "comm_modify vel yes", "neighbor 0.3 bin",
             f"fix shear all deform 1 {DEFORM}", "fix drag all lubcontact/drag eta 0.1",
             "compute p all pressure NULL virial", "compute pfix all pressure NULL fix",
             "thermo_style custom step c_pfix[4]", "thermo_modify format float %.10g",
             "thermo 1", "run 1", "print 'without fix_modify: $(c_pfix[4]:%.10g)'",
             "fix_modify drag virial yes", "run 1",
             "print 'with fix_modify virial yes: $(c_pfix[4]:%.10g)'"]
    rc, screen, _ = run_deck(again, tmp_path)
    assert rc == 0, screen[-1500:]
    assert "without fix_modify: 0\n" in screen
    value = float(screen.split("with fix_modify virial yes: ")[1].split()[0])
    assert value != 0.0


def fix_modify_error(tmp_path, line):
    cmds = spheres_in_a_sheared_box(n=2, virial="no") + [line, "run 0"]
    rc, screen, _ = run_deck(cmds, tmp_path, timeout=60)
    assert rc != 0, screen[-1500:]
    errors = [s for s in screen.splitlines() if "ERROR" in s]
    assert errors, screen[-1500:]
    return errors[0]


@pytest.mark.parametrize("line,old,new", [
    ("fix_modify drag virial maybe", "Illegal fix_modify command",
     "Expected boolean parameter instead of 'maybe'"),
    ("fix_modify drag energy yes", "Illegal fix_modify command",
     "Fix drag lubcontact/drag does not support fix_modify energy command"),
    ("fix_modify drag bogus yes", "Illegal fix_modify command",
     "Fix drag lubcontact/drag does not support fix_modify bogus command"),
    ("fix_modify drag virial", "Illegal fix_modify command",
     "Illegal fix_modify virial command: missing argument"),
])
def test_fix_modify_errors_are_lammps_own(tmp_path, line, old, new):
    expected = old if lammps_version() <= 20210929 else new
    assert expected in fix_modify_error(tmp_path, line)


# ---- in.reversal's column s_d ----------------------------------------------


def tiny_reversal(tmp_path, name, *words):
    out = tmp_path / f"{name}.dat"
    args = [launcher(), "-in", "in.reversal", "-log", str(tmp_path / f"log.{name}"),
            "-screen", "none", "-var", "N", "100", "-var", "pre_strain", "0.03",
            "-var", "rest_strain", "0.01", "-var", "post_strain", "0.12", "-var", "npoints", "3",
            "-var", "per_decade", "2", "-var", "gdot", "0.01", "-var", "out", str(out),
            "-var", "pdf_prefix", str(tmp_path / f"pdf_{name}")] + list(words)
    subprocess.run(args, cwd=os.path.join(EXAMPLES, "reversal"), env=subprocess_env(), check=True)
    return analysis.read_table(str(out))


def test_reversal_deck_writes_the_drag_stress_beside_the_pair_stress(tmp_path):
    without = tiny_reversal(tmp_path, "without")
    assert np.all(without["s_d"] == 0.0)
    drag = tiny_reversal(tmp_path, "drag", "-var", "drag_scale", "1")
    assert np.all(np.isfinite(drag["s_d"]))
    sheared = drag["phase"] != 2
    assert np.all(drag["s_d"][sheared] != 0.0)
    # a small part beside the pair stress, which stays the pair style's
    assert np.all(np.abs(drag["s_d"][sheared]) < 0.2 * np.abs(drag["s"][sheared]))


@pytest.mark.ranks
def test_same_virial_on_1_and_2_ranks(tmp_path):
    """Global and summed per-atom virial of the drag (with pair lubcontact)
    on one rank and on two, each rank tallying its own atoms."""
    printed = ("print 'virial " + " ".join(f"$(c_p[{k}]:%.17g)" for k in range(1, 7)) + " "
               + " ".join(f"$(c_ssum[{k}]:%.17g)" for k in range(1, 7)) + "'")
    cmds = spheres_in_a_sheared_box(pair=True) + ["fix nve all nve/sphere", "run 20", printed]
    values = []
    for nprocs in (1, 2):
        workdir = tmp_path / f"np{nprocs}"
        workdir.mkdir()
        rc, screen, _ = run_deck(cmds, workdir, nprocs=nprocs, timeout=120)
        assert rc == 0, screen[-1500:]
        line = next(s for s in screen.splitlines() if s.startswith("virial "))
        values.append(np.array([float(w) for w in line.split()[1:]]))
    np.testing.assert_allclose(values[1], values[0], rtol=1e-9, atol=1e-12 * np.abs(values[0]).max())
    assert np.abs(values[0][:6]).max() > 0.0
