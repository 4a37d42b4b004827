"""A small dense sheared suspension (N = 200, phi = 0.5, packed as in
examples/shear/in.shear): conservation and invariance of the pair forces
under settings that must not change them (newton, neighbour-list rebuild
schedule, box flips, restart, number of MPI ranks).

Each comparison runs a few hundred steps of fix deform xy erate ... remap v +
fix nve/sphere with contacts and lubrication active, and compares per-atom
forces, torques and the virial stress to 1e-8 relative."""

import os
import shutil
import tempfile

import numpy as np
import pytest

from conftest import build_paths, new_lammps, pack_suspension, run_deck, shear_commands

STEPS = 300
TOL = 1e-8


@pytest.fixture(scope="module")
def packing(tmp_path_factory):
    path = str(tmp_path_factory.mktemp("packing") / "packed.data")
    L = pack_suspension(path)
    return path, L


def gathered(lmp):
    """Forces, torques, positions (by atom ID, all ranks) and the stress."""
    out = {q: np.array(lmp.gather_atoms(q, 1, 3), dtype=float).reshape(-1, 3)
           for q in ("f", "torque", "x")}
    out["stress"] = np.array(lmp.numpy.extract_compute("stress", 0, 1)[:6], dtype=float)
    return out


def sheared(packing, steps=STEPS, extra=(), **settings):
    lmp = new_lammps()
    lmp.commands_list(shear_commands(*packing, **settings) + list(extra))
    lmp.command(f"run {steps}")
    out = gathered(lmp)
    lmp.close()
    return out


def relative_difference(a, b):
    return np.abs(a - b).max() / np.abs(b).max()


def assert_same(a, b, tol=TOL, what=("f", "torque", "stress")):
    for q in what:
        d = relative_difference(a[q], b[q])
        assert d < tol, f"{q} differs by {d:.3g} (relative)"


@pytest.fixture(scope="module")
def reference_run(packing):
    return sheared(packing)


# ---------------------------------------------------------------------------


def test_the_sheared_packing_has_contacts_and_lubrication(packing):
    lmp = new_lammps()
    lmp.commands_list(shear_commands(*packing) +
                      ["compute pl all pair/local p1 p2 p3 p4 p5 p6"])
    lmp.command(f"run {STEPS}")
    pl = np.array(lmp.numpy.extract_compute("pl", 2, 2), dtype=float)
    lmp.close()
    gap = pl[:, 5]
    assert (gap < 0).sum() >= 10                      # contacts
    assert np.abs(pl[gap < 0, 3]).max() > 0           # with tangential history
    assert ((gap > 0) & (gap < 0.05)).sum() >= 50     # lubricated gaps
    assert np.abs(pl[:, 0]).max() > 0 and np.abs(pl[:, 1]).max() > 0


def test_pair_forces_sum_to_zero(reference_run):
    f = reference_run["f"]
    total = f.sum(axis=0)
    assert np.abs(total).max() < 1e-12 * np.abs(f).sum()
    assert np.abs(f).max() > 1e-3          # the forces themselves are not negligible


def test_shear_stress_is_positive(reference_run):
    # the suspension resists the shear: -P_xy > 0
    assert -reference_run["stress"][3] > 0


def test_newton_pair_off_gives_the_same_forces(packing, reference_run):
    assert_same(sheared(packing, newton="off"), reference_run)


def cpu_flags():
    with open("/proc/cpuinfo") as f:
        return set(next((line.split() for line in f if line.startswith("flags")), []))


@pytest.mark.parametrize("kernel", ["generic", "simd"])
def test_the_loops_of_each_build_give_the_same_forces(packing, reference_run, kernel):
    # the reference runs kernel auto: the batch loop where the build has one
    assert_same(sheared(packing, kernel=kernel), reference_run)


def test_one_type_of_two_sizes_gives_the_same_forces(packing, reference_run):
    # with every sphere in type 1 the pair style runs its one-pair loop (the
    # batch loop, which the reference runs, needs one radius per type); both
    # types have the same coefficients, so the physics is the same
    one_type = ["set type 2 type 1"]
    assert_same(sheared(packing, extra=one_type), reference_run)
    assert_same(sheared(packing, extra=one_type, kernel="generic"), reference_run)


def test_kernel_auto_runs_batches_as_wide_as_the_cpu_has(packing, tmp_path):
    rc, screen, _ = run_deck(shear_commands(*packing) + ["run 0"], tmp_path)
    assert rc == 0, screen[-1500:]
    assert "pair lubcontact: force loop in batches of" in screen, screen[-1500:]
    if build_paths().get("arch") == "native":    # the build's vectors are this CPU's
        flags = cpu_flags()
        want = ("8 pairs (AVX-512" if "avx512f" in flags else
                "4 pairs (AVX" if "avx" in flags else "2 pairs (SSE2")
        assert want in screen, screen[-1500:]


@pytest.mark.parametrize("every,check", [(10, "yes"), (1, "no")])
def test_neighbour_rebuild_schedule_does_not_matter(packing, reference_run, every, check):
    # every 1 check no rebuilds the list on every step, the harshest test of
    # the history surviving rebuilds
    assert_same(sheared(packing, every=every, check=check), reference_run)


def test_history_survives_a_box_flip(packing):
    # strain 0.5 (tilt half the box) flips the box to -0.5: atoms are remapped
    # and the list rebuilt.  Same run with and without flipping.
    gdot, steps = 0.5, 1100
    runs = []
    for flip in ("yes", "no"):
        lmp = new_lammps()
        cmds = shear_commands(*packing, gdot=gdot)
        cmds = [c.replace("flip yes", f"flip {flip}") for c in cmds]
        lmp.commands_list(cmds)
        lmp.command(f"run {steps}")
        runs.append(gathered(lmp))
        runs[-1]["xy"] = lmp.extract_box()[2]
        lmp.close()
    flipped, unflipped = runs
    assert flipped["xy"] < 0 < unflipped["xy"]      # one flipped, the other did not
    assert_same(flipped, unflipped, tol=1e-7)


# ---------------------------------------------------------------------------
# restart: 150 steps, write_restart, read_restart in a new instance, 150 steps,
# against the same two runs of 150 steps in one instance.  Settings a restart
# file does not hold (fixes, comm_modify vel yes, neighbour settings, computes)
# are issued again.
#
# The reference is the run split in two, not one run of 300 steps: in LAMMPS
# a run boundary itself changes a sheared trajectory with velocity-dependent
# forces.  Within a run the force pass of step n sees the ghost images of the
# box fix deform left at step n-1 and the half-step velocities of
# velocity-Verlet; the setup pass of the next run sees the current box and
# full-step velocities.  LAMMPS's own gran/hooke/history shows the same
# (test_a_run_boundary_changes_a_sheared_run_in_stock_lammps_too below).
# ---------------------------------------------------------------------------

HALF = STEPS // 2


@pytest.fixture(scope="module")
def split_run(packing):
    lmp = new_lammps()
    lmp.commands_list(shear_commands(*packing))
    lmp.command(f"run {HALF}")
    lmp.command(f"run {STEPS - HALF}")
    out = gathered(lmp)
    lmp.close()
    return out


def test_a_run_boundary_changes_a_sheared_run_in_stock_lammps_too(packing):
    # why the restart tests compare with a split run: gran/hooke/history with
    # no damping (forces from positions and history only) gives different
    # forces at step 150 and in the setup of a 'run 0' right after it, as the
    # ghost images move to the box of step 150
    lmp = new_lammps()
    cmds = shear_commands(*packing)
    k = cmds.index("pair_style lubcontact")
    cmds[k:k + 2] = ["pair_style gran/hooke/history 20000 NULL 0 0 0.2 0", "pair_coeff * *"]
    lmp.commands_list(cmds)
    lmp.command(f"run {HALF}")
    at_step = np.array(lmp.gather_atoms("f", 1, 3), dtype=float)
    lmp.command("run 0")
    at_setup = np.array(lmp.gather_atoms("f", 1, 3), dtype=float)
    lmp.close()
    assert relative_difference(at_setup, at_step) > 1e-3


def test_restart_in_a_new_python_instance_continues_the_run(packing, split_run, tmp_path):
    restart = str(tmp_path / "half.restart")
    first = new_lammps()
    first.commands_list(shear_commands(*packing))
    first.command(f"run {HALF}")
    first.command(f"write_restart {restart}")
    first.close()
    log = str(tmp_path / "log.second")
    second = new_lammps(extra=["-log", log])
    second.command(f"read_restart {restart}")
    second.commands_list(shear_commands(*packing, read=False))
    second.command(f"run {STEPS - HALF}")
    out = gathered(second)
    second.close()
    with open(log) as f:
        assert "Unused restart file peratom fix info" not in f.read()
    assert_same(out, split_run)


def dump_commands(name):
    return [f"write_dump all custom {name} id fx fy fz tqx tqy tqz modify sort id "
            "format float %.17g",
            'print "STRESS $(c_stress[1]:%.17g) $(c_stress[2]:%.17g) $(c_stress[3]:%.17g) '
            '$(c_stress[4]:%.17g) $(c_stress[5]:%.17g) $(c_stress[6]:%.17g)"']


def read_dump(workdir, name, screen):
    table = np.loadtxt(os.path.join(workdir, name), skiprows=9)
    stress = [line for line in screen.splitlines() if line.startswith("STRESS")][-1]
    return {"f": table[:, 1:4], "torque": table[:, 4:7],
            "stress": np.array([float(v) for v in stress.split()[1:]])}


def restart_decks(packing, before=()):
    """(split, writer, reader) decks; 'before' goes ahead of the pair style
    in the writer (e.g. another pair style used for packing)."""
    settings = shear_commands(*packing)
    k = settings.index("pair_style lubcontact")
    writer_settings = settings[:k] + list(before) + settings[k:]
    split = settings + [f"run {HALF}", f"run {STEPS - HALF}"] + dump_commands("split.dump")
    writer = writer_settings + [f"run {HALF}", "write_restart half.restart",
                                f"run {STEPS - HALF}"] + dump_commands("writer.dump")
    reader = ["read_restart half.restart"] + shear_commands(*packing, read=False) + \
        [f"run {STEPS - HALF}"] + dump_commands("reader.dump")
    return split, writer, reader


def run_restart_decks(packing, tmp_path, before=()):
    results = {}
    for name, deck in zip(("split", "writer", "reader"), restart_decks(packing, before)):
        rc, screen, log = run_deck(deck, tmp_path)
        assert rc == 0, screen[-2000:]
        results[name] = read_dump(str(tmp_path), name + ".dump", screen)
        results[name]["log"] = log
    return results


def test_restart_in_a_new_process_continues_the_run(packing, split_run, tmp_path):
    r = run_restart_decks(packing, tmp_path)
    assert_same(r["split"], split_run, tol=1e-12)     # the launcher and Python agree
    assert_same(r["writer"], r["split"])    # writing a restart changes nothing (but order)
    assert "Unused restart file" not in r["reader"]["log"]
    assert_same(r["reader"], r["split"])


def test_restart_after_packing_with_another_pair_style(packing, tmp_path):
    # the workflow of examples/shear/in.shear: pair_style soft to pack, then
    # lubcontact.  Regression: the history fix used to be numbered by a
    # process-wide count of pair styles, so the file named ...LUBCONTACT1 while
    # the reading process created ...LUBCONTACT0 and the history was dropped
    r = run_restart_decks(packing, tmp_path, before=["pair_style soft 1.0", "pair_coeff * * 0.0"])
    assert_same(r["writer"], r["split"])
    assert_same(r["reader"], r["split"])


# ---------------------------------------------------------------------------
# 1 vs 2 MPI ranks
# ---------------------------------------------------------------------------


@pytest.mark.mpi
@pytest.mark.parametrize("newton", ["on", "off"])
def test_two_ranks_give_the_serial_forces(newton):
    from mpi4py import MPI
    comm = MPI.COMM_WORLD
    serial = None
    workdir = None
    if comm.rank == 0:
        workdir = tempfile.mkdtemp(prefix="lubcontact-mpi-")
        path = os.path.join(workdir, "packed.data")
        L = pack_suspension(path, comm=MPI.COMM_SELF)
        lmp = new_lammps(comm=MPI.COMM_SELF)
        lmp.commands_list(shear_commands(path, L, newton=newton))
        lmp.command(f"run {STEPS}")
        serial = gathered(lmp)
        lmp.close()
        serial["setup"] = (path, L)
    serial = comm.bcast(serial, root=0)
    path, L = serial["setup"]
    lmp = new_lammps(comm=comm)
    lmp.commands_list(shear_commands(path, L, newton=newton))
    lmp.command(f"run {STEPS}")
    nlocal = lmp.extract_setting("nlocal")
    parallel = gathered(lmp)
    lmp.close()
    comm.Barrier()
    if comm.rank == 0:
        shutil.rmtree(workdir, ignore_errors=True)
    assert comm.allreduce(nlocal) == 200 and 0 < nlocal < 200
    assert_same(parallel, serial)
