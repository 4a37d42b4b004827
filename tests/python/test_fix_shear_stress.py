"""fix lubcontact/shear_stress: the rate law of its doc page, step by step;
the box follows the rate it gives; it holds a sheared suspension's stress
at the target; its state survives a restart."""

import math

import pytest
from lammps import LMP_STYLE_GLOBAL, LMP_TYPE_SCALAR, LMP_TYPE_VECTOR

from conftest import new_lammps, pack_suspension, shear_commands

DT = 0.001
GDOT = 0.1
TAU = 0.01
ETA_F = 0.1    # pair lubcontact's eta in set base: the default eta_min


@pytest.fixture(scope="module")
def packing(tmp_path_factory):
    path = tmp_path_factory.mktemp("shear_stress") / "packing.data"
    L = pack_suspension(str(path), N=100, phi=0.5, seed=4321, steps=(2000, 1000))
    return str(path), L


def output(lmp, k, fix_id="ss"):
    """Component k (1-based, as f_ss[k]) of the fix's vector."""
    return lmp.extract_fix(fix_id, LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR, k - 1)


def controlled(packing, target, extra="", presteps=500):
    """The packing sheared at GDOT for presteps, then under the fix at target."""
    path, L = packing
    lmp = new_lammps()
    cmds = shear_commands(path, L, gdot=GDOT, dt=DT)
    lmp.commands_list(cmds)
    lmp.command(f"run {presteps}")
    lmp.commands_list([
        "unfix shear",
        f"fix ss all lubcontact/shear_stress {target} tau {TAU} rate0 {GDOT} {extra}",
        "variable tilt equal f_ss[3]", "variable hrate equal f_ss[4]",
        "fix shear all deform 1 xy variable v_tilt v_hrate remap v flip yes",
    ])
    return lmp


def test_each_step_follows_the_rate_law(packing):
    lmp = controlled(packing, 0.05)
    rate = GDOT
    for _ in range(5):
        lmp.command("run 1")
        sigma, target, new_rate = output(lmp, 5), output(lmp, 6), output(lmp, 1)
        assert target == 0.05
        eta = sigma / rate
        assert eta >= ETA_F    # the sheared packing's viscosity is far above the fluid's
        expected = rate + (DT / TAU) * (target - sigma) / eta
        assert new_rate == pytest.approx(expected, rel=1e-12, abs=0)
        assert output(lmp, 7) == pytest.approx(eta, rel=1e-12)
        rate = new_rate
    lmp.close()


def test_the_box_and_strain_follow_the_rate(packing):
    lmp = controlled(packing, 0.05)
    lmp.command("run 0")
    ly = lmp.extract_box()[1][1] - lmp.extract_box()[0][1]
    xy0, strain0 = lmp.extract_box()[2], output(lmp, 2)
    rates = []
    for _ in range(20):
        rates.append(output(lmp, 1))
        lmp.command("run 1")
    # the strain of a step is the rate given at the step before
    assert output(lmp, 2) - strain0 == pytest.approx(sum(rates) * DT, rel=1e-12)
    xy = lmp.extract_box()[2]
    assert xy - xy0 == pytest.approx(sum(rates) * DT * ly, rel=1e-9)
    # within one run, f_ss[3] is the tilt change since the run began
    lmp.command("run 10")
    assert lmp.extract_box()[2] - xy == pytest.approx(output(lmp, 3), rel=1e-9)
    assert output(lmp, 4) == pytest.approx(output(lmp, 1) * ly, rel=1e-12)
    lmp.close()


def test_it_holds_the_stress_at_the_target(packing):
    # the target: half the stress the rate GDOT gives (its mean over the last
    # 1000 steps of rate control); the controlled stress's mean over 3000 steps
    # must be within 2 % of it (its fluctuations are about 20 % step to step,
    # the controller's time constant 10 steps), the rate well below GDOT
    path, L = packing
    lmp = new_lammps()
    lmp.commands_list(shear_commands(path, L, gdot=GDOT, dt=DT))
    lmp.commands_list(["compute s all lubcontact/stress",
                       "variable sxy equal c_s[1][4]",
                       "fix sa all ave/time 1 1000 2000 v_sxy"])
    lmp.command("run 2000")
    steady = lmp.extract_fix("sa", LMP_STYLE_GLOBAL, LMP_TYPE_SCALAR)
    assert steady > 0
    target = 0.5 * steady
    lmp.commands_list([
        "unfix sa", "unfix shear",
        f"fix ss all lubcontact/shear_stress {target!r} tau {TAU} rate0 {GDOT}",
        "variable tilt equal f_ss[3]", "variable hrate equal f_ss[4]",
        "fix shear all deform 1 xy variable v_tilt v_hrate remap v flip yes",
        "run 1000",
        "fix held all ave/time 1 3000 6000 f_ss[5] f_ss[1] v_sxy",
        "run 3000"])
    held = [lmp.extract_fix("held", LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR, k) for k in range(3)]
    assert held[0] == pytest.approx(target, rel=0.02)
    assert held[2] == pytest.approx(held[0], rel=1e-9)    # the fix's stress is the compute's
    assert held[1] < 0.8 * GDOT
    lmp.close()


def test_a_restart_keeps_the_rate_and_strain(packing, tmp_path):
    lmp = controlled(packing, 0.05)
    lmp.command("run 50")
    rate, strain = output(lmp, 1), output(lmp, 2)
    restart = str(tmp_path / "ss.restart")
    lmp.command(f"write_restart {restart}")
    lmp.close()
    again = new_lammps()
    again.commands_list([
        f"read_restart {restart}", "comm_modify vel yes", "neighbor 0.1 bin",
        "neigh_modify every 1 delay 0 check yes", f"timestep {DT}", "fix nve all nve/sphere",
        # rate0 differs: the restart file's rate applies
        f"fix ss all lubcontact/shear_stress 0.05 tau {TAU} rate0 {2 * GDOT}",
        "variable tilt equal f_ss[3]", "variable hrate equal f_ss[4]",
        "fix shear all deform 1 xy variable v_tilt v_hrate remap v flip yes", "run 0"])
    assert output(again, 1) == rate
    assert output(again, 2) == strain
    again.close()


def controlled_rates(path, L, comm, steps=20):
    """The fix's rate and strain after each of `steps` steps from the packing."""
    lmp = new_lammps(comm=comm)
    lmp.commands_list(shear_commands(path, L, gdot=GDOT, dt=DT))
    lmp.commands_list([
        "run 200", "unfix shear",
        f"fix ss all lubcontact/shear_stress 0.05 tau {TAU} rate0 {GDOT}",
        "variable tilt equal f_ss[3]", "variable hrate equal f_ss[4]",
        "fix shear all deform 1 xy variable v_tilt v_hrate remap v flip yes"])
    values = []
    for _ in range(steps):
        lmp.command("run 1")
        values.append((output(lmp, 1), output(lmp, 2), output(lmp, 5)))
    lmp.close()
    return values


@pytest.mark.mpi
def test_two_ranks_give_the_rates_of_one():
    import os
    import tempfile
    from mpi4py import MPI
    comm = MPI.COMM_WORLD
    folder = comm.bcast(tempfile.mkdtemp(prefix="lubcontact-ss-") if comm.rank == 0 else None,
                        root=0)
    path = os.path.join(folder, "packing.data")
    L = pack_suspension(path, N=100, phi=0.5, seed=4321, steps=(2000, 1000), comm=comm)
    comm.Barrier()
    parallel = controlled_rates(path, L, comm)
    serial = controlled_rates(path, L, MPI.COMM_SELF)
    for (rp, sp, tp), (rs, ss, ts) in zip(parallel, serial):
        assert rp == pytest.approx(rs, rel=1e-9)
        assert sp == pytest.approx(ss, rel=1e-9)
        assert tp == pytest.approx(ts, rel=1e-9)
