"""MPI invariance: a sheared dense suspension (N = 200, phi = 0.5, packed as in
examples/shear/in.shear) gives the same stresses (compute lubcontact/stress,
every row) and microstructure (compute lubcontact/micro: vector and PDF(h))
on 1, 2 and 4 ranks and with the processor grid varied, to 1e-8 relative
after a few hundred steps, while atoms in contact change rank.

Each run is the launcher in a child `mpirun -np K` (4 ranks oversubscribe 2
cores), so these tests run from a serial pytest (marker `ranks`, ctest entry
pytest.ranks)."""

import os

import numpy as np
import pytest

from conftest import pack_suspension, run_deck, shear_commands

pytestmark = pytest.mark.ranks

STEPS = 600
GDOT = 1.0          # strain 0.6 in STEPS: enough non-affine motion to move atoms between ranks
TOL = 1e-8
STRESS_ROWS = 11    # the pair rows and the kinetic row of compute lubcontact/stress
STRESS_COLS = 7
MICRO_ENTRIES = 24
PDF_BINS = 6
GRIDS = [(2, "2 1 1"), (2, "1 2 1"), (4, "2 2 1"), (4, "1 1 4")]


@pytest.fixture(scope="module")
def packing(tmp_path_factory):
    path = str(tmp_path_factory.mktemp("packing") / "packed.data")
    L = pack_suspension(path)
    return path, L


def invariance_deck(packing, grid):
    """The sheared run of test_pair_system.py, on a given processor grid, with
    both computes printed at full precision at the end, and the owning rank
    of every atom and the gap of every pair dumped at the start and the end."""
    cmds = shear_commands(*packing, gdot=GDOT)
    cmds.insert(cmds.index("boundary p p p") + 1, f"processors {grid}")
    cmds += [
        "compute S all lubcontact/stress kinetic yes",
        f"compute M all lubcontact/micro fc_min 0.0 pdf -0.01 0.05 {PDF_BINS}",
        "compute own all property/atom proc",
        "compute ends all property/local patom1 patom2",
        "compute gap all pair/local p6",
        # thermo on the last step makes both computes current for the prints
        "thermo_style custom step c_S[1][1] c_M[1] c_M[1][2]",
        f"thermo {STEPS}",
        f"dump owners all custom {STEPS // 2} owners.txt id c_own",
        "dump_modify owners sort id",
        f"dump pairs all local {STEPS // 2} pairs.txt c_ends[1] c_ends[2] c_gap",
        f"run {STEPS}",
    ]
    for row in range(1, STRESS_ROWS + 1):
        values = " ".join(f"$(c_S[{row}][{col}]:%.17g)" for col in range(1, STRESS_COLS + 1))
        cmds.append(f'print "S {values}" append values.txt screen no')
    values = " ".join(f"$(c_M[{k}]:%.17g)" for k in range(1, MICRO_ENTRIES + 1))
    cmds.append(f'print "M {values}" append values.txt screen no')
    for row in range(1, PDF_BINS + 1):
        values = " ".join(f"$(c_M[{row}][{col}]:%.17g)" for col in (1, 2, 3))
        cmds.append(f'print "H {values}" append values.txt screen no')
    return cmds


def read_dump_blocks(path, columns):
    """The snapshots of a dump file (steps 0, STEPS/2, STEPS) as arrays."""
    blocks, rows = [], None
    with open(path) as f:
        lines = f.read().splitlines()
    k = 0
    while k < len(lines):
        if lines[k].startswith("ITEM: ATOMS") or lines[k].startswith("ITEM: ENTRIES"):
            rows = []
            blocks.append(rows)
        elif lines[k].startswith("ITEM:"):
            rows = None
        elif rows is not None and lines[k].strip():
            rows.append([float(w) for w in lines[k].split()[:columns]])
        k += 1
    return [np.array(b).reshape(-1, columns) for b in blocks]


_runs = {}


def sheared_on(packing, nprocs, grid, tmp_path_factory):
    key = (nprocs, grid)
    if key not in _runs:
        folder = tmp_path_factory.mktemp("ranks%d-%s" % (nprocs, grid.replace(" ", "x")))
        code, screen, log = run_deck(invariance_deck(packing, grid), folder, nprocs=nprocs,
                                     timeout=300)
        assert code == 0, screen[-3000:]
        assert f"on {nprocs} procs" in log
        values = {"S": [], "M": [], "H": []}
        with open(os.path.join(str(folder), "values.txt")) as f:
            for line in f:
                words = line.split()
                values[words[0]].append([float(w) for w in words[1:]])
        out = {q: np.array(v) for q, v in values.items()}
        out["owners"] = read_dump_blocks(os.path.join(str(folder), "owners.txt"), 2)
        out["pairs"] = read_dump_blocks(os.path.join(str(folder), "pairs.txt"), 3)
        _runs[key] = out
    return _runs[key]


def assert_same(parallel, serial, what):
    """Every entry to TOL relative to the largest entry of its row."""
    for q in ("S", "M", "H"):
        a, b = parallel[q], serial[q]
        assert a.shape == b.shape, f"{what}: {q} has shape {a.shape}, serially {b.shape}"
        scale = np.abs(b).max(axis=1, keepdims=True)
        scale[scale == 0.0] = 1.0
        d = (np.abs(a - b) / scale).max()
        assert d < TOL, f"{what}: {q} differs from the serial run by {d:.3g} (relative)"


# ---------------------------------------------------------------------------


def test_the_serial_run_is_dense_sheared_and_in_contact(packing, tmp_path_factory):
    serial = sheared_on(packing, 1, "1 1 1", tmp_path_factory)
    S, M = serial["S"], serial["M"][0]
    assert S.shape == (STRESS_ROWS, STRESS_COLS) and M.shape == (MICRO_ENTRIES,)
    assert S[0, 3] > 0                       # shear stress of the pairs
    assert abs(S[6, 3]) > 0 and abs(S[8, 3]) > 0    # contacts, with tangential forces
    assert M[0] > 0.5 and M[2] > 3.0         # contact and interaction coordination numbers
    assert serial["H"][:, 2].sum() > 200     # pairs in the PDF(h) bins


@pytest.mark.parametrize("nprocs,grid", GRIDS)
def test_ranks_and_grid_give_the_serial_stress_and_microstructure(packing, tmp_path_factory,
                                                                 nprocs, grid):
    serial = sheared_on(packing, 1, "1 1 1", tmp_path_factory)
    parallel = sheared_on(packing, nprocs, grid, tmp_path_factory)
    assert_same(parallel, serial, f"{nprocs} ranks, processors {grid}")


@pytest.mark.parametrize("nprocs,grid", GRIDS)
def test_contacts_change_rank_during_the_run(packing, tmp_path_factory, nprocs, grid):
    """The comparison above covers history moving between ranks: some
    contacts that last through the second half of the run have an atom that
    changed its owner meanwhile, and some join atoms of different ranks."""
    run = sheared_on(packing, nprocs, grid, tmp_path_factory)
    start, end = run["owners"][1], run["owners"][2]    # half-way and at the end
    assert (start[:, 0] == end[:, 0]).all()
    owner_start = dict(zip(start[:, 0].astype(int), start[:, 1].astype(int)))
    owner_end = dict(zip(end[:, 0].astype(int), end[:, 1].astype(int)))
    assert len(set(owner_end.values())) == nprocs
    moved = {tag for tag in owner_start if owner_start[tag] != owner_end[tag]}
    assert len(moved) >= 1

    def contacts(block):
        return {tuple(sorted((int(a), int(b)))) for a, b, gap in block if gap < 0.0}

    lasting = contacts(run["pairs"][1]) & contacts(run["pairs"][2])
    assert len(lasting) >= 10
    assert any(a in moved or b in moved for a, b in lasting)
    assert any(owner_end[a] != owner_end[b] for a, b in lasting)
