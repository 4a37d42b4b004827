"""fix lubcontact/drag against formulas a reader can check by hand: Stokes
drag F = -6 pi eta a (v - u(x)), T = -8 pi eta a^3 (w - Omega), against the
affine flow of the deforming box."""

import math
import os

import numpy as np
import pytest
from lammps import LMP_STYLE_ATOM, LMP_STYLE_GLOBAL, LMP_TYPE_ARRAY, LMP_TYPE_SCALAR

from conftest import (coeff_line, new_lammps, pack_suspension, per_atom, run_deck,
                      shear_commands, sphere_commands)

ETA = 0.1
DT = 0.001


def one_sphere(x=(0.0, 0.0, 0.0), v=(0.0, 0.0, 0.0), w=(0.0, 0.0, 0.0), d=1.0, fix="eta 0.1",
               box=None, deform=None, integrate=True):
    """Commands for one sphere with the drag, and fix nve/sphere if integrate;
    box is (L, xy tilt) for a triclinic box [0, L]^3, deform a fix deform's
    arguments (fix deform sets the box's rates for runs of at least one step)."""
    cmds = ["units lj", "atom_style sphere", "atom_modify map array", "boundary p p p",
            "comm_modify vel yes"]
    if box:
        L, tilt = box
        cmds += [f"region box prism 0 {L} 0 {L} 0 {L} {tilt} 0 0", "create_box 1 box"]
    else:
        cmds += ["region box block -10 10 -10 10 -10 10", "create_box 1 box"]
    cmds += [f"create_atoms 1 single {x[0]!r} {x[1]!r} {x[2]!r} units box",
             f"set atom 1 diameter {d!r} density 1.0",
             f"set atom 1 vx {v[0]!r} vy {v[1]!r} vz {v[2]!r}",
             f"set atom 1 omega {w[0]!r} {w[1]!r} {w[2]!r}",
             "neighbor 0.3 bin", f"timestep {DT}"]
    if integrate:
        cmds.append("fix nve all nve/sphere")
    if deform:
        cmds.append(f"fix shear all deform 1 {deform}")
    cmds.append(f"fix drag all lubcontact/drag {fix}")
    return cmds


def run_sphere(cmds):
    lmp = new_lammps()
    lmp.commands_list(cmds)
    return lmp


def drag_of(lmp, fix_id="drag"):
    """Per-atom force and torque of the drag, rows by atom ID (serial)."""
    nlocal = lmp.extract_setting("nlocal")
    array = np.array(lmp.numpy.extract_fix(fix_id, LMP_STYLE_ATOM, LMP_TYPE_ARRAY)[:nlocal])
    tag = np.array(lmp.numpy.extract_atom("id")[:nlocal])
    return array[np.argsort(tag)]


def power_of(lmp, fix_id="drag"):
    return lmp.extract_fix(fix_id, LMP_STYLE_GLOBAL, LMP_TYPE_SCALAR)


def sphere_mass(d):
    return math.pi / 6 * d**3


# ---- the formulas -----------------------------------------------------------


def test_force_torque_and_power_of_a_moving_sphere_in_fluid_at_rest():
    d, v, w = 0.8, (0.3, -0.2, 0.1), (0.5, 0.0, -1.5)
    lmp = run_sphere(one_sphere(v=v, w=w, d=d) + ["run 0"])
    a = d / 2
    ct, cr = 6 * math.pi * ETA * a, 8 * math.pi * ETA * a**3
    drag = drag_of(lmp)[0]
    np.testing.assert_allclose(drag[:3], -ct * np.array(v), rtol=1e-14)
    np.testing.assert_allclose(drag[3:], -cr * np.array(w), rtol=1e-14)
    assert power_of(lmp) == pytest.approx(ct * np.dot(v, v) + cr * np.dot(w, w), rel=1e-14)
    lmp.close()


def test_isolated_sphere_relaxes_exponentially():
    """v(t) = v0 exp(-6 pi eta a t / m) and w(t) = w0 exp(-8 pi eta a^3 t / I),
    to within two timesteps of time over several relaxation times."""
    d = 1.0
    a, m = d / 2, sphere_mass(d)
    tau_v = m / (6 * math.pi * ETA * a)
    tau_w = 0.4 * m * a**2 / (8 * math.pi * ETA * a**3)
    lmp = run_sphere(one_sphere(v=(1.0, 0.0, 0.0), w=(0.0, 0.0, 2.0), d=d))
    lmp.command("run 0")
    checked = 0
    for k in range(1, 41):
        lmp.command("run 50")
        t = k * 50 * DT
        vx = per_atom(lmp, "v")[0][0]
        wz = per_atom(lmp, "omega")[0][2]
        assert math.exp(-(t + 2 * DT) / tau_v) <= vx <= math.exp(-(t - 2 * DT) / tau_v), (t, vx)
        if t < 4 * tau_w:
            assert 2 * math.exp(-(t + 2 * DT) / tau_w) <= wz <= 2 * math.exp(-(t - 2 * DT) / tau_w), (t, wz)
            checked += 1
    assert checked >= 10 and 40 * 50 * DT > 3 * tau_v
    lmp.close()


@pytest.mark.parametrize("origin,u_zero_at", [("lower", 0.0), ("center", 5.0)])
def test_sphere_moving_with_the_imposed_shear_flow_feels_nothing(origin, u_zero_at):
    gdot, y = 0.1, 7.0
    u = gdot * (y - u_zero_at)
    lmp = run_sphere(one_sphere(x=(4.0, y, 5.0), v=(u, 0.0, 0.0), w=(0.0, 0.0, -gdot / 2),
                                box=(10.0, 3.0), deform=f"xy erate {gdot} remap v",
                                fix=f"eta 0.1 origin {origin}") + ["run 1"])
    scale = 6 * math.pi * ETA * 0.5 * gdot * 10.0    # the drag of a sphere at rest at y = L_y
    assert np.abs(drag_of(lmp)[0]).max() < 1e-13 * scale
    lmp.command("run 300")
    assert np.abs(drag_of(lmp)[0]).max() < 1e-13 * scale
    assert per_atom(lmp, "v")[0][0] == pytest.approx(u, rel=1e-12)
    lmp.close()


def test_reversed_shear_in_xz_and_no_rotation():
    # u_x = gdot z with gdot < 0; rotation no leaves the spin alone
    gdot, z = -0.2, 3.0
    cmds = one_sphere(x=(5.0, 5.0, z), v=(0.0, 0.0, 0.0), w=(0.0, 1.0, 0.0), box=(10.0, 0.0),
                      deform=f"xz erate {gdot} remap v", fix="eta 0.1 rotation no",
                      integrate=False)
    lmp = run_sphere(cmds + ["run 1"])
    a = 0.5
    drag = drag_of(lmp)[0]
    np.testing.assert_allclose(drag[:3], [6 * math.pi * ETA * a * gdot * z, 0, 0], rtol=1e-13)
    assert np.all(drag[3:] == 0.0)
    lmp.close()


def test_sphere_at_rest_takes_up_the_flow_and_spins_at_half_the_vorticity():
    gdot, y = 0.1, 7.0
    lmp = run_sphere(one_sphere(x=(4.0, y, 5.0), box=(10.0, 0.0),
                                deform=f"xy erate {gdot} remap v"))
    lmp.command("run 4000")        # 7 translational, 24 rotational relaxation times
    vx = per_atom(lmp, "v")[0][0]
    y_now = per_atom(lmp, "x")[0][1]
    wz = per_atom(lmp, "omega")[0][2]
    assert vx == pytest.approx(gdot * y_now, rel=2e-3)
    assert wz == pytest.approx(-gdot / 2, rel=1e-9)
    lmp.close()


def test_crossing_the_sheared_boundary_keeps_the_drag_continuous():
    """A sphere that crosses y = L_y of a tilted box comes back at y = 0 with
    its velocity remapped by fix deform; the drag is taken against the flow
    of where it is, so it does not jump (it would by 6 pi eta a gdot L_y
    if the flow of the side it left were used)."""
    gdot, L = 0.1, 10.0
    cmds = one_sphere(x=(5.0, L - 0.05, 5.0), v=(gdot * (L - 0.05), 0.4, 0.0), box=(L, 4.0),
                      deform=f"xy erate {gdot} remap v flip no")
    lmp = run_sphere(cmds + ["run 0"])
    ys, fx = [], []
    for _ in range(60):
        lmp.command("run 5")
        ys.append(per_atom(lmp, "x")[0][1])
        fx.append(drag_of(lmp)[0][0])
    assert max(ys) > L - 0.01 and min(ys) < 0.2, "the sphere did not cross"
    jump = 6 * math.pi * ETA * 0.5 * gdot * L
    assert np.abs(np.diff(fx)).max() < 1e-3 * jump
    lmp.close()


def test_viscosity_from_the_pair_style():
    """Without eta the fix takes pair lubcontact's (one value for all type pairs)."""
    spheres = [dict(x=(0.0, 0.0, 0.0), d=1.0, v=(0.2, 0.0, 0.0)),
               dict(x=(5.0, 0.0, 0.0), d=1.4, v=(0.0, -0.1, 0.0))]
    lmp = new_lammps()
    lmp.commands_list(sphere_commands(spheres, pair_coeff=coeff_line((0.25, 0.001, 0.05, 2e4, 5e3, 0.2, 0.0))))
    lmp.commands_list(["fix drag all lubcontact/drag", "run 0"])
    drag = drag_of(lmp)
    assert drag[0][0] == pytest.approx(-6 * math.pi * 0.25 * 0.5 * 0.2, rel=1e-14)
    assert drag[1][1] == pytest.approx(-6 * math.pi * 0.25 * 0.7 * -0.1, rel=1e-14)
    lmp.close()


def test_scale_from_a_variable():
    lmp = run_sphere(one_sphere(v=(1.0, 0.0, 0.0), fix="eta 0.1 scale v_s")[:-1] +
                     ["variable s equal 2.5", "fix drag all lubcontact/drag eta 0.1 scale v_s",
                      "run 0"])
    assert drag_of(lmp)[0][0] == pytest.approx(-2.5 * 6 * math.pi * ETA * 0.5, rel=1e-14)
    lmp.close()


def test_group_members_only():
    spheres = [dict(x=(0.0, 0.0, 0.0), d=1.0, v=(0.2, 0.0, 0.0)),
               dict(x=(5.0, 0.0, 0.0), d=1.0, v=(0.2, 0.0, 0.0))]
    lmp = new_lammps()
    lmp.commands_list(sphere_commands(spheres) +
                      ["group first id 1", "fix drag first lubcontact/drag eta 0.1", "run 0"])
    drag = drag_of(lmp)
    assert drag[0][0] < 0 and np.all(drag[1] == 0.0)
    lmp.close()


# ---- stability and errors (the arguments' errors are rows of test_bad_input.py)


def critical_scale(d=1.0):
    """The scale at which dt = DT is the rotational drag's critical timestep 2 I / c_r."""
    a, m = d / 2, sphere_mass(d)
    return 2 * 0.4 * m * a**2 / (8 * math.pi * ETA * a**3) / DT


def test_just_below_the_critical_timestep_the_decay_is_stable():
    scale = 0.95 * critical_scale()
    lmp = run_sphere(one_sphere(v=(1.0, 0.0, 0.0), w=(0.0, 0.0, 1.0),
                                fix=f"eta 0.1 scale {scale!r}") + ["run 2000"])
    assert abs(per_atom(lmp, "omega")[0][2]) < 1e-3
    assert abs(per_atom(lmp, "v")[0][0]) < 1e-3
    lmp.close()


def screen_error(tmp_path, cmds, nprocs=1):
    rc, screen, _ = run_deck(cmds, tmp_path, nprocs=nprocs, timeout=60)
    assert rc not in (0, -6, -11, 134, 139), f"rc {rc}\n" + screen[-1500:]
    errors = [line for line in screen.splitlines() if "ERROR" in line]
    assert errors, screen[-1500:]
    return errors[0]


def test_above_the_critical_timestep_the_run_stops(tmp_path):
    scale = 1.05 * critical_scale()
    message = screen_error(tmp_path, one_sphere(v=(1.0, 0.0, 0.0), fix=f"eta 0.1 scale {scale!r}")
                           + ["run 10"])
    assert "fix lubcontact/drag: the timestep 0.001 is above the drag's critical timestep" in message
    assert "so the integration is unstable: reduce the timestep below" in message


def test_a_variable_scale_that_grows_past_the_limit_stops_the_run(tmp_path):
    cmds = one_sphere(v=(1.0, 0.0, 0.0))[:-1] + [
        f"variable s equal 0.5*{critical_scale()!r}*(1+step/50)",
        "fix drag all lubcontact/drag eta 0.1 scale v_s", "run 200"]
    rc, screen, log = run_deck(cmds, tmp_path, timeout=60)
    assert rc != 0 and "above the drag's critical timestep" in screen
    assert "Step" in screen    # it stopped during the run, not at set-up


def test_inaccurate_timestep_warns(tmp_path):
    scale = 0.3 * critical_scale()
    rc, screen, _ = run_deck(one_sphere(fix=f"eta 0.1 scale {scale!r}") + ["run 1"], tmp_path)
    assert rc == 0
    assert "WARNING: fix lubcontact/drag: the timestep 0.001 is more than a tenth" in screen


def test_needs_remap_v(tmp_path):
    cmds = one_sphere(box=(10.0, 0.0), deform="xy erate 0.1 remap x") + ["run 0"]
    assert "fix lubcontact/drag: fix deform must use 'remap v'" in screen_error(tmp_path, cmds)


def test_needs_an_eta_without_pair_lubcontact(tmp_path):
    assert ("there is no pair lubcontact: give 'eta VALUE'"
            in screen_error(tmp_path, one_sphere(fix="") + ["run 0"]))


def test_pair_eta_must_be_one_value(tmp_path):
    spheres = [dict(x=(0.0, 0.0, 0.0), d=1.0, type=1), dict(x=(5.0, 0.0, 0.0), d=1.0, type=2)]
    coeffs = [coeff_line((0.1, 0.001, 0.05, 2e4, 5e3, 0.2, 0.0), "1 1"),
              coeff_line((0.2, 0.001, 0.05, 2e4, 5e3, 0.2, 0.0), "2 2")]
    cmds = sphere_commands(spheres, ntypes=2, pair_coeff=coeffs) + [
        "fix drag all lubcontact/drag", "run 0"]
    message = screen_error(tmp_path, cmds)
    assert "pair lubcontact's eta differs between type pairs (1 1: 0.1, 1 2: 0.15" in message


def test_needs_atom_style_sphere(tmp_path):
    cmds = ["units lj", "atom_style atomic", "region box block 0 5 0 5 0 5", "create_box 1 box",
            "fix drag all lubcontact/drag eta 0.1"]
    assert "fix lubcontact/drag requires atom_style sphere" in screen_error(tmp_path, cmds)


# ---- restart ----------------------------------------------------------------


def test_restart_says_when_the_settings_change(tmp_path):
    first = one_sphere(v=(1.0, 0.0, 0.0), fix="eta 0.1 scale 2") + ["run 10", "write_restart drag.restart"]
    rc, screen, _ = run_deck(first, tmp_path)
    assert rc == 0, screen[-1500:]
    again = ["read_restart drag.restart", "comm_modify vel yes", "fix nve all nve/sphere"]
    rc, screen, _ = run_deck(again + ["fix drag all lubcontact/drag eta 0.1 scale 2", "run 10"], tmp_path)
    assert rc == 0 and "settings differ" not in screen
    rc, screen, _ = run_deck(again + ["fix drag all lubcontact/drag eta 0.1 scale 3", "run 10"], tmp_path)
    assert rc == 0
    assert ("WARNING: fix lubcontact/drag drag: settings differ from those in the restart file "
            "(eta 0.100000, scale 2, rotation yes, origin lower); the new ones apply") in screen


# ---- ranks and newton -------------------------------------------------------


@pytest.fixture(scope="module")
def packing(tmp_path_factory):
    path = str(tmp_path_factory.mktemp("drag_packing") / "packed.data")
    return path, pack_suspension(path)


def drag_dump(packing, tmp_path, nprocs, newton):
    """Drag force and torque of every sphere after a sheared run with pair
    lubcontact, sorted by atom ID."""
    cmds = shear_commands(*packing, gdot=1.0, newton=newton) + [
        "fix drag all lubcontact/drag",
        "dump d all custom 200 drag.txt id f_drag[1] f_drag[2] f_drag[3] f_drag[4] f_drag[5] f_drag[6]",
        "dump_modify d sort id format float %.17g",
        "run 200"]
    tmp_path.mkdir()
    rc, screen, _ = run_deck(cmds, tmp_path, nprocs=nprocs, timeout=300)
    assert rc == 0, screen[-1500:]
    with open(os.path.join(str(tmp_path), "drag.txt")) as f:
        lines = f.read().splitlines()
    last = max(k for k, line in enumerate(lines) if line.startswith("ITEM: ATOMS"))
    return np.array([[float(w) for w in line.split()] for line in lines[last + 1:]])


@pytest.mark.ranks
def test_same_drag_on_1_2_4_ranks_and_with_newton_off(packing, tmp_path):
    reference = drag_dump(packing, tmp_path / "serial", 1, "on")
    assert np.abs(reference[:, 1:]).max() > 1e-3    # the spheres lag the flow: there is a drag
    for nprocs, newton in [(2, "on"), (4, "on"), (1, "off"), (2, "off")]:
        other = drag_dump(packing, tmp_path / f"np{nprocs}_{newton}", nprocs, newton)
        np.testing.assert_array_equal(other[:, 0], reference[:, 0])
        np.testing.assert_allclose(other[:, 1:], reference[:, 1:], rtol=1e-8,
                                   atol=1e-8 * np.abs(reference[:, 1:]).max(),
                                   err_msg=f"{nprocs} ranks, newton {newton}")
