"""compute lubcontact/stress against an independent NumPy evaluation.

The expected values are computed here from docs/physics.rst (sections Geometry to Stress)
and the pair's force law as documented (symmetrised resistances, surface
relative velocity, linear springs with Coulomb cap, h_eff = max(h, h_min)),
never from the package's C++ kernels.  The NumPy part (``reference_*``,
``find_pairs``, ``stress_rows``) takes arrays and returns arrays; LAMMPS is
only used to produce the values under test.  test_compute_micro.py reuses it.

Row/column layout of the compute's global array (0-based here, 1-based in
LAMMPS's c_ID[row][col]): rows total, lubrication, lub normal, lub tangential,
lub opening, lub closing, contact, contact normal, contact tangential,
repulsion (, kinetic); columns sigma_xx yy zz xy xz yz, P.
"""

import math
import os

import numpy as np
import pytest
from lammps import LMP_STYLE_GLOBAL, LMP_TYPE_ARRAY, LMP_TYPE_VECTOR

import reference as ref
from conftest import fmt, new_lammps

# ---------------------------------------------------------------------------
# Row indices (0-based) of the compute's array
# ---------------------------------------------------------------------------
TOTAL, LUB, LUB_N, LUB_T, LUB_OPEN, LUB_CLOSE, CON, CON_N, CON_T, REP, KIN = range(11)
# virial component m is del[ROW[m]] * F[COL[m]]  (xx yy zz xy xz yz)
VROW = (0, 1, 2, 0, 0, 1)
VCOL = (0, 1, 2, 1, 2, 2)

# eta h_min h_max k_n k_t mu_p k_rep of the hand-built clusters
CLUSTER_COEFFS = dict(eta=0.1, h_min=0.002, h_max=0.05, k_n=20000.0, k_t=20000.0 * 2.0 / 7.0,
                      mu_p=0.2, k_rep=0.01)
DT = 0.001
HIST_STEPS = 7    # non-setup passes of the cluster runs: one contact then slides, one sticks


# ---------------------------------------------------------------------------
# One pair, from the NumPy reference of the pair physics (reference.py)
# ---------------------------------------------------------------------------


def reference_pair(delta, ai, aj, vi, vj, wi, wj, coeffs, history_steps=0, dt=DT):
    """Everything the force pass knows of one pair, from the notes.

    delta = x_i - x_j (with the periodic image of j); forces are on i.
    history_steps: number of non-setup force passes at these fixed positions
    and velocities, so that the tangential spring is u = steps*dt*dv_t (then
    capped at mu_p |F_n| with u rescaled)."""
    delta = np.asarray(delta, float)
    n, _, h = ref.geometry(delta, np.zeros(3), ai, aj)
    dvt_full = ref.surface_velocity(n, vi, vj, wi, wj, ai, aj)
    vn = float(dvt_full @ n)
    dvt = dvt_full - vn * n
    lub = ref.lubrication(n, h, vi, vj, wi, wj, ai, aj, coeffs["eta"], coeffs["h_min"],
                          coeffs["h_max"])
    f_lub_n, f_lub_t = lub["fn"], lub["ft"]
    f_con_n, f_con_t, _, _ = ref.contact(n, h, history_steps * dt * dvt, coeffs["k_n"],
                                         coeffs["k_t"], coeffs["mu_p"])
    f_rep = ref.repulsion(n, h, coeffs["k_rep"], coeffs["h_min"], coeffs["h_max"])
    return dict(delta=delta, n=n, h=h, vn=vn, dvt=dvt, f_lub_n=f_lub_n, f_lub_t=f_lub_t,
                f_con_n=f_con_n, f_con_t=f_con_t, f_rep=f_rep)


# ---------------------------------------------------------------------------
# Pairs of a small periodic (possibly tilted) box, by brute force over images
# ---------------------------------------------------------------------------


def cell_matrix(lo, hi, xy=0.0, xz=0.0, yz=0.0):
    """Columns are the periodic lattice vectors a, b, c of a LAMMPS box."""
    lx, ly, lz = (hi[k] - lo[k] for k in range(3))
    return np.array([[lx, xy, xz], [0.0, ly, yz], [0.0, 0.0, lz]])


def find_pairs(x, radius, cell, h_max, nimage=2):
    """All (i, j, delta, image) with i < j and h < h_max, where the image of
    j is x_j + p a + q b + s c (image = (p, q, s), |p|,|q|,|s| <= nimage) and
    delta = x_i - (image of x_j).  Returns a list."""
    x = np.asarray(x, float)
    radius = np.asarray(radius, float)
    images = np.array([(p, q, s) for p in range(-nimage, nimage + 1)
                       for q in range(-nimage, nimage + 1)
                       for s in range(-nimage, nimage + 1)], float)
    shifts = images @ cell.T
    iu, ju = np.triu_indices(len(x), k=1)
    d = (x[iu] - x[ju])[:, None, :] - shifts[None, :, :]
    h = np.linalg.norm(d, axis=2) - (radius[iu] + radius[ju])[:, None]
    k, s = np.nonzero(h < h_max)
    return [(int(iu[a]), int(ju[a]), d[a, b], images[b]) for a, b in zip(k, s)]


def reference_records(x, v, w, radius, cell, coeffs, history_steps=0, xy_rate=0.0):
    """reference_pair() of every interacting pair, with i and j (0-based).

    xy_rate: d(xy)/dt of a deforming box (fix deform xy erate: erate * L_y);
    the image of j across the y boundary (q = +-1) then moves with
    v_j + q xy_rate e_x (Lees-Edwards, fix deform remap v)."""
    records = []
    for i, j, delta, image in find_pairs(x, radius, cell, coeffs["h_max"]):
        vj = np.asarray(v[j], float) + np.array([image[1] * xy_rate, 0.0, 0.0])
        rec = reference_pair(delta, radius[i], radius[j], v[i], vj, w[i], w[j], coeffs,
                             history_steps)
        rec["i"], rec["j"], rec["image"] = i, j, image
        records.append(rec)
    return records


def _components(delta, force):
    return np.array([delta[VROW[m]] * force[VCOL[m]] for m in range(6)])


def _stress_and_pressure(virial, volume):
    """sigma = -virial/V (xx yy zz xy xz yz), P = trace(virial)/(3V)."""
    return np.append(-virial / volume, (virial[0] + virial[1] + virial[2]) / (3.0 * volume))


def stress_rows(records, volume, kinetic_virial=None, group=None):
    """Expected array of compute lubcontact/stress from reference records.

    group: set of 0-based atom indices; a pair counts if both are in it."""
    w = np.zeros((10, 6))
    for rec in records:
        if group is not None and not (rec["i"] in group and rec["j"] in group):
            continue
        d = rec["delta"]
        lub = rec["f_lub_n"] + rec["f_lub_t"]
        w[LUB_N] += _components(d, rec["f_lub_n"])
        w[LUB_T] += _components(d, rec["f_lub_t"])
        w[LUB_OPEN if rec["vn"] > 0.0 else LUB_CLOSE] += _components(d, lub)
        w[CON_N] += _components(d, rec["f_con_n"])
        w[CON_T] += _components(d, rec["f_con_t"])
        w[REP] += _components(d, rec["f_rep"])
        # the composite rows straight from the total forces
        w[LUB] += _components(d, lub)
        w[CON] += _components(d, rec["f_con_n"] + rec["f_con_t"])
        w[TOTAL] += _components(d, lub + rec["f_con_n"] + rec["f_con_t"] + rec["f_rep"])
    rows = [_stress_and_pressure(w[r], volume) for r in range(10)]
    if kinetic_virial is not None:
        rows.append(_stress_and_pressure(kinetic_virial, volume))
    return np.array(rows)


def kinetic_virial(mass, v, stream=None):
    """sum m v' v' (xx yy zz xy xz yz), v' = v - stream."""
    vp = np.asarray(v, float) - (0.0 if stream is None else stream)
    m = np.asarray(mass, float)
    return np.array([np.sum(m * vp[:, VROW[k]] * vp[:, VCOL[k]]) for k in range(6)])


def assert_close(actual, expected, rtol=1e-10, floor=1e-14, what=""):
    """Entry-wise |a - e| <= rtol |e| + floor * max|e| (floor guards zeros)."""
    actual = np.asarray(actual, float)
    expected = np.asarray(expected, float)
    assert actual.shape == expected.shape, what
    scale = max(np.max(np.abs(expected)), 1e-300)
    bad = np.abs(actual - expected) > rtol * np.abs(expected) + floor * scale
    if bad.any():
        idx = [tuple(int(c) + 1 for c in k) for k in np.argwhere(bad)]
        raise AssertionError(f"{what}: mismatch at 1-based {idx[:8]}\nactual\n{actual}\nexpected\n"
                             f"{expected}")


# ---------------------------------------------------------------------------
# Hand-built cluster of 6 spheres
# ---------------------------------------------------------------------------

BOX = 8.0
TILT = 2.0


def _unit(v):
    v = np.asarray(v, float)
    return v / np.linalg.norm(v)


def cluster_layout(tilt=0.0):
    """Unwrapped centres, diameters, velocities and spins of the cluster.

    1-2 contact (overlap 0.004), 2-4 contact (overlap 0.01) across the y
    boundary (the sheared one when the box is tilted), 1-3 gap 0.0012 < h_min,
    3-5 gap 0.01 across the x boundary, 4-6 gap 0.052 just beyond h_max
    (inside the neighbour cutoff, must not count)."""
    d = np.array([1.0, 1.0, 1.2, 1.4, 0.8, 0.8])
    a = d / 2
    x = np.zeros((6, 3))
    # shifted with the tilt so that 3-5 crosses the x boundary in both boxes
    x[0] = (1.5 + tilt * 7.0 / BOX, 7.0, 4.0)
    x[1] = x[0] + _unit((0.6, 0.7, -0.2)) * (a[0] + a[1] - 0.004)
    x[3] = x[1] + _unit((0.3, 0.9, 0.3)) * (a[1] + a[3] - 0.01)
    x[5] = x[3] + _unit((0.8, 0.2, -0.6)) * (a[3] + a[5] + 0.052)
    x[2] = x[0] + _unit((-0.9, -0.3, 0.4)) * (a[0] + a[2] + 0.0012)
    x[4] = x[2] + _unit((-1.0, -0.2, 0.3)) * (a[2] + a[4] + 0.01)
    rng = np.random.default_rng(2024)
    v = rng.uniform(-0.5, 0.5, size=(6, 3))
    w = rng.uniform(-0.5, 0.5, size=(6, 3))
    density = np.array([1.0, 1.0, 1.0, 2.0, 1.0, 0.5])
    return x, d, v, w, density


def wrap(x, cell, lo):
    frac = np.linalg.solve(cell, (np.asarray(x) - lo).T).T
    return x - (cell @ np.floor(frac).T).T


def cluster_commands(tilted, newton="on", coeffs=CLUSTER_COEFFS, extra=()):
    """Commands building the cluster; returns (commands, wrapped x, d, v, w, mass, cell)."""
    tilt = TILT if tilted else 0.0
    x, d, v, w, density = cluster_layout(tilt)
    lo = np.zeros(3)
    hi = np.full(3, BOX)
    cell = cell_matrix(lo, hi, xy=tilt)
    xw = wrap(x, cell, lo)
    region = (f"region box prism 0 {BOX} 0 {BOX} 0 {BOX} {tilt} 0 0" if tilted
              else f"region box block 0 {BOX} 0 {BOX} 0 {BOX}")
    cmds = ["units lj", "atom_style sphere", "atom_modify map array", "boundary p p p",
            f"newton {newton}", "comm_modify vel yes", region, "create_box 1 box"]
    for k in range(6):
        cmds.append("create_atoms 1 single " + " ".join(fmt(c) for c in xw[k]) + " units box")
        cmds.append(f"set atom {k + 1} diameter {fmt(d[k])} density {fmt(density[k])}")
        cmds.append(f"set atom {k + 1} vx {fmt(v[k, 0])} vy {fmt(v[k, 1])} vz {fmt(v[k, 2])}")
        cmds.append(f"set atom {k + 1} omega {fmt(w[k, 0])} {fmt(w[k, 1])} {fmt(w[k, 2])}")
    c = coeffs
    cmds += ["pair_style lubcontact estimate no",
             "pair_coeff * * " + " ".join(fmt(c[k]) for k in
                                          ("eta", "h_min", "h_max", "k_n", "k_t", "mu_p", "k_rep")),
             "neighbor 0.3 bin", "neigh_modify every 1 delay 0 check yes", f"timestep {DT}"]
    cmds += list(extra)
    mass = density * math.pi / 6.0 * d**3
    return cmds, xw, d, v, w, mass, cell


def global_array(lmp, cid):
    return np.array(lmp.numpy.extract_compute(cid, LMP_STYLE_GLOBAL, LMP_TYPE_ARRAY), dtype=float)


def global_vector(lmp, cid):
    return np.array(lmp.numpy.extract_compute(cid, LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR), dtype=float)


def run_cluster(tilted, newton, steps, computes, coeffs=CLUSTER_COEFFS, extra=()):
    """Build the cluster, define the computes, run `steps` steps without
    integrator (positions and velocities stay put, the tangential history
    grows by dt*dv_t per step); returns (lmp, wrapped x, d, v, w, mass, cell)."""
    cmds, xw, d, v, w, mass, cell = cluster_commands(tilted, newton, coeffs, extra)
    lmp = new_lammps()
    lmp.commands_list(cmds + list(computes) + [f"run {steps}"])
    assert lmp.get_natoms() == 6
    return lmp, xw, d, v, w, mass, cell


# The cluster itself: sanity of the intended geometry (so that the tests
# below really cover contacts, h < h_min, both boundaries, both signs of dh/dt).
def test_cluster_covers_the_cases():
    for tilted in (False, True):
        _, xw, d, v, w, mass, cell = cluster_commands(tilted)
        recs = reference_records(xw, v, w, d / 2, cell, CLUSTER_COEFFS, history_steps=HIST_STEPS)
        pairs = {(r["i"], r["j"]) for r in recs}
        assert pairs == {(0, 1), (1, 3), (0, 2), (2, 4)}
        h = {(r["i"], r["j"]): r["h"] for r in recs}
        assert h[(0, 1)] < 0 and h[(1, 3)] < 0 and 0 < h[(0, 2)] < CLUSTER_COEFFS["h_min"]
        # 2-4 is across the y boundary (the sheared one when tilted), 3-5 across x only
        image = {(r["i"], r["j"]): r["image"] for r in recs}
        assert abs(image[(1, 3)][1]) == 1 and image[(1, 3)][2] == 0
        assert abs(image[(2, 4)][0]) == 1 and image[(2, 4)][1] == 0 and image[(2, 4)][2] == 0
        assert not image[(0, 1)].any() and not image[(0, 2)].any()
        vns = [r["vn"] for r in recs]
        assert min(vns) < 0 < max(vns)
        # one contact slides (capped), one sticks
        caps = [np.linalg.norm(r["f_con_t"]) / (CLUSTER_COEFFS["mu_p"] * np.linalg.norm(r["f_con_n"]))
                for r in recs if r["h"] < 0]
        assert min(caps) < 1.0 - 1e-6 and max(caps) == pytest.approx(1.0, rel=1e-12)


@pytest.mark.parametrize("tilted", [False, True], ids=["orthogonal", "tilted"])
@pytest.mark.parametrize("newton", ["on", "off"])
@pytest.mark.parametrize("steps", [0, HIST_STEPS])
def test_cluster_every_row_and_column(tilted, newton, steps):
    lmp, xw, d, v, w, mass, cell = run_cluster(
        tilted, newton, steps, ["compute S all lubcontact/stress kinetic yes",
                                "compute S2 all lubcontact/stress"])
    actual = global_array(lmp, "S")
    plain = global_array(lmp, "S2")
    volume = BOX**3
    recs = reference_records(xw, v, w, d / 2, cell, CLUSTER_COEFFS, history_steps=steps)
    # no fix deform: no streaming profile, the kinetic row is sum m v v
    expected = stress_rows(recs, volume, kinetic_virial(mass, v))
    lmp.close()
    assert actual.shape == (11, 7) and plain.shape == (10, 7)
    assert_close(actual, expected, what="lubcontact/stress")
    assert_close(plain, expected[:10], what="lubcontact/stress without kinetic")
    # the parts the test must exercise are really nonzero
    for row in (LUB_N, LUB_T, LUB_OPEN, LUB_CLOSE, CON_N, REP, KIN):
        assert np.max(np.abs(expected[row])) > 0
    assert (np.max(np.abs(expected[CON_T])) > 0) == (steps > 0)


def test_cluster_group_pairs_with_both_atoms_in_group():
    # atoms 1 2 3 4 (1-based): pairs 1-2, 1-3, 2-4 count, 3-5 does not
    lmp, xw, d, v, w, mass, cell = run_cluster(
        True, "on", HIST_STEPS, ["group g id 1 2 3 4", "compute S g lubcontact/stress kinetic yes"])
    actual = global_array(lmp, "S")
    lmp.close()
    recs = reference_records(xw, v, w, d / 2, cell, CLUSTER_COEFFS, history_steps=HIST_STEPS)
    group = {0, 1, 2, 3}
    expected = stress_rows(recs, BOX**3, kinetic_virial(mass[:4], v[:4]), group=group)
    assert_close(actual, expected, what="group g")
    everything = stress_rows(recs, BOX**3, kinetic_virial(mass, v))
    assert not np.allclose(expected, everything)


def test_cluster_sums_reset_every_pass():
    # a second 'run 0' at new velocities must give the new pass alone
    cmds, xw, d, v, w, mass, cell = cluster_commands(True)
    lmp = new_lammps()
    lmp.commands_list(cmds + ["compute S all lubcontact/stress", "run 0",
                              "velocity all scale 2.0", "run 0"])
    actual = global_array(lmp, "S")
    vnew = np.array(lmp.numpy.extract_atom("v")[:6], dtype=float)
    tag = np.array(lmp.numpy.extract_atom("id")[:6])
    vnew = vnew[np.argsort(tag)]
    lmp.close()
    recs = reference_records(xw, vnew, w, d / 2, cell, CLUSTER_COEFFS)
    assert_close(actual, stress_rows(recs, BOX**3), what="after second run 0")


# ---------------------------------------------------------------------------
# A dense sheared bidisperse suspension
# ---------------------------------------------------------------------------

DENSE_N = 100
DENSE_PHI = 0.55
DENSE_ERATE = 0.2
DENSE_COEFFS = dict(eta=0.1, h_min=0.001, h_max=0.05, k_n=20000.0, k_t=5714.285714, mu_p=0.2,
                    k_rep=0.0)
DENSE_COEFF = "pair_coeff * * " + " ".join(
    fmt(DENSE_COEFFS[k]) for k in ("eta", "h_min", "h_max", "k_n", "k_t", "mu_p", "k_rep"))
DENSE_FC_MIN = 2.0          # about half of the contacts of the dense state
DENSE_PDF = (-0.01, 0.05, 6)
DENSE_COMPUTES = ["compute S all lubcontact/stress kinetic yes",
                  "compute M all lubcontact/micro fc_min {} pdf {} {} {}".format(DENSE_FC_MIN,
                                                                                *DENSE_PDF),
                  "compute P all pressure NULL pair"]


def dense_build_commands(newton="on", nshear=800):
    """Pack DENSE_N spheres (1:1.4) with a soft push-off, then shear them
    with pair lubcontact and fix deform xy erate (Lees-Edwards)."""
    ds = 2.4 / 2.8
    dl = 1.4 * ds
    vp = (DENSE_N / 2) * math.pi / 6 * (ds**3 + dl**3)
    L = (vp / DENSE_PHI)**(1.0 / 3.0)
    return [
        "units lj", "atom_style sphere", "boundary p p p", "comm_modify vel yes",
        f"newton {newton}",
        f"region box prism 0 {L} 0 {L} 0 {L} 0 0 0", "create_box 2 box",
        f"create_atoms 1 random {DENSE_N // 2} 4321 NULL",
        f"create_atoms 2 random {DENSE_N // 2} 4322 NULL",
        f"set type 1 diameter {ds}", f"set type 2 diameter {dl}", "set group all density 1.0",
        f"pair_style soft {dl}", f"pair_coeff 1 1 0.0 {ds}",
        f"pair_coeff 1 2 0.0 {0.5 * (ds + dl)}", f"pair_coeff 2 2 0.0 {dl}",
        "variable pf equal ramp(1.0,300.0)", "fix grow all adapt 1 pair soft a * * v_pf",
        "fix drag all viscous 2.0", "fix move all nve/sphere", "timestep 0.005", "run 3000",
        "unfix grow", "unfix drag",
        "pair_style lubcontact estimate no", DENSE_COEFF,
        "neighbor 0.1 bin", "neigh_modify every 1 delay 0 check yes",
        "velocity all set 0 0 0", "timestep 0.001",
        f"fix shear all deform 1 xy erate {DENSE_ERATE} remap v flip yes",
        f"run {nshear}",
    ]


def write_dense_data(path, comm=None):
    lmp = new_lammps(comm=comm)
    lmp.commands_list(dense_build_commands() + [f"write_data {path}"])
    lmp.close()


@pytest.fixture(scope="module")
def dense_data(tmp_path_factory):
    path = str(tmp_path_factory.mktemp("dense") / "dense.data")
    write_dense_data(path)
    return path


def dense_from_data(path, newton="on", comm=None, extra=()):
    """The dense state read back, sheared on by fix deform (no integrator yet)."""
    lmp = new_lammps(comm=comm)
    lmp.commands_list(["units lj", "atom_style sphere", f"newton {newton}",
                       "comm_modify vel yes", f"read_data {path}",
                       "pair_style lubcontact estimate no", DENSE_COEFF,
                       "neighbor 0.1 bin", "neigh_modify every 1 delay 0 check yes",
                       "timestep 0.001",
                       f"fix shear all deform 1 xy erate {DENSE_ERATE} remap v flip yes"]
                      + DENSE_COMPUTES + list(extra))
    return lmp


def dense_state(lmp):
    """Per-atom state sorted by ID (serial instance) and the periodic cell."""
    nlocal = lmp.extract_setting("nlocal")
    order = np.argsort(np.array(lmp.numpy.extract_atom("id")[:nlocal]))
    state = {name: np.array(lmp.numpy.extract_atom(name)[:nlocal], float)[order]
             for name in ("x", "v", "omega", "radius", "rmass")}
    boxlo, boxhi, xy, yz, xz, _, _ = lmp.extract_box()
    state["cell"] = cell_matrix(boxlo, boxhi, xy=xy, xz=xz, yz=yz)
    state["boxlo"] = np.asarray(boxlo, float)
    return state


def dense_values(lmp):
    return dict(S=global_array(lmp, "S"), M=global_vector(lmp, "M"), H=global_array(lmp, "M"),
                P=global_vector(lmp, "P"),
                p=lmp.extract_compute("P", LMP_STYLE_GLOBAL, 0))


def dense_run_values(path, newton="on", comm=None, steps=30):
    """Values after 'run 0' and after `steps` steps of sheared dynamics."""
    lmp = dense_from_data(path, newton, comm)
    lmp.command("run 0")
    first = dense_values(lmp)
    lmp.commands_list(["fix move all nve/sphere", f"run {steps}"])
    second = dense_values(lmp)
    lmp.close()
    return first, second


def dense_one_step(path):
    """One sheared step without integrator: the pass of step 1 sees the
    data-file positions, velocities and box, fix deform's rate (the run is
    one step long) and a tangential history of dt dv_t.  Returns the
    instance (for the computes) and the state before the step."""
    lmp = dense_from_data(path)
    state = dense_state(lmp)
    lmp.command("run 1")
    ly = state["cell"][1, 1]
    state["xy_rate"] = DENSE_ERATE * ly
    return lmp, state


def test_dense_splits_sum_and_total_is_the_pair_virial(dense_data):
    lmp = dense_from_data(dense_data)
    lmp.commands_list(["fix move all nve/sphere", "run 50"])
    S = global_array(lmp, "S")
    P = global_vector(lmp, "P")
    p = lmp.extract_compute("P", LMP_STYLE_GLOBAL, 0)
    lmp.close()
    scale = np.max(np.abs(S[:10]))
    assert scale > 0
    tight = 1e-13 * scale
    # every row is populated in a dense sheared state (no repulsion here)
    for row in (LUB_N, LUB_T, LUB_OPEN, LUB_CLOSE, CON_N, CON_T):
        assert np.max(np.abs(S[row, :6])) > 1e-6 * scale
    assert np.all(S[REP] == 0.0)
    np.testing.assert_allclose(S[LUB_N] + S[LUB_T], S[LUB], rtol=0, atol=tight)
    np.testing.assert_allclose(S[LUB_OPEN] + S[LUB_CLOSE], S[LUB], rtol=0, atol=tight)
    np.testing.assert_allclose(S[CON_N] + S[CON_T], S[CON], rtol=0, atol=tight)
    np.testing.assert_allclose(S[LUB] + S[CON] + S[REP], S[TOTAL], rtol=0, atol=tight)
    # tangential forces carry no pressure
    assert abs(S[LUB_T, 6]) < tight and abs(S[CON_T, 6]) < tight
    # LAMMPS's pair pressure tensor is minus the stress; its scalar is P
    pscale = np.max(np.abs(P))
    np.testing.assert_allclose(S[TOTAL, :6], -P, rtol=0, atol=1e-12 * pscale)
    assert S[TOTAL, 6] == pytest.approx(p, rel=1e-12)
    # positive shear rate, positive shear stress; compressive P positive
    assert S[TOTAL, 3] > 0 and S[TOTAL, 6] > 0


def test_dense_sheared_step_every_entry_against_numpy(dense_data):
    """Full NumPy check of one sheared step of the dense state: 100 spheres,
    triclinic box with xy != 0, pairs across every boundary, Lees-Edwards
    velocities of the images across the sheared one, contact history."""
    lmp, st = dense_one_step(dense_data)
    S = global_array(lmp, "S")
    lmp.close()
    assert abs(st["cell"][0, 1]) > 0.1
    recs = reference_records(st["x"], st["v"], st["omega"], st["radius"], st["cell"],
                             DENSE_COEFFS, history_steps=1, xy_rate=st["xy_rate"])
    assert len(recs) > 2 * DENSE_N    # dense: more interacting pairs than spheres
    assert any(r["image"][1] != 0 for r in recs)
    stream = np.zeros_like(st["v"])
    stream[:, 0] = DENSE_ERATE * (st["x"][:, 1] - st["boxlo"][1])
    volume = np.linalg.det(st["cell"])
    expected = stress_rows(recs, volume, kinetic_virial(st["rmass"], st["v"], stream))
    assert_close(S, expected, rtol=1e-9, floor=1e-12, what="dense sheared step")
    assert expected[TOTAL, 3] > 0


def test_dense_run0_has_no_lees_edwards_shift(dense_data):
    """LAMMPS's fix deform takes its rate from the length of the run, which
    is zero for 'run 0': the images across the sheared boundary then move
    with the velocities of their atoms, and the stress is that of NumPy
    without the shift.  (Documented in compute_lubcontact_stress.rst.)"""
    lmp = dense_from_data(dense_data)
    st = dense_state(lmp)
    lmp.command("run 0")
    S = global_array(lmp, "S")
    lmp.close()
    recs = reference_records(st["x"], st["v"], st["omega"], st["radius"], st["cell"],
                             DENSE_COEFFS)
    expected = stress_rows(recs, np.linalg.det(st["cell"]), kinetic_virial(st["rmass"], st["v"]))
    assert_close(S, expected, rtol=1e-9, floor=1e-12, what="dense run 0")


def test_dense_kinetic_row_is_relative_to_the_streaming_profile(dense_data):
    lmp = dense_from_data(dense_data)
    lmp.commands_list(["fix move all nve/sphere", "run 40"])
    S = global_array(lmp, "S")
    st = dense_state(lmp)
    lmp.close()
    volume = np.linalg.det(st["cell"])
    # fix deform xy erate: v_stream = (erate (y - ylo), 0, 0)
    stream = np.zeros_like(st["v"])
    stream[:, 0] = DENSE_ERATE * (st["x"][:, 1] - st["boxlo"][1])
    expected = _stress_and_pressure(kinetic_virial(st["rmass"], st["v"], stream), volume)
    assert_close(S[KIN], expected, rtol=1e-11, floor=1e-13, what="kinetic row")
    # and it is not the raw m v v
    raw = _stress_and_pressure(kinetic_virial(st["rmass"], st["v"]), volume)
    assert abs(raw[0] - expected[0]) > 1e-3 * abs(expected[0])


def _compare_runs(a, b, rtol, what):
    for key in ("S", "M", "H", "P"):
        scale = max(np.max(np.abs(a[key])), 1e-300)
        np.testing.assert_allclose(b[key], a[key], rtol=0, atol=rtol * scale,
                                   err_msg=f"{what}: {key}")


def test_dense_newton_on_and_off_agree(dense_data):
    on = dense_run_values(dense_data, "on")
    off = dense_run_values(dense_data, "off")
    _compare_runs(on[0], off[0], 1e-12, "run 0")
    # after 30 steps the trajectories differ only by summation order
    _compare_runs(on[1], off[1], 1e-9, "after 30 steps")
    assert np.max(np.abs(on[1]["S"][CON_T])) > 0


@pytest.mark.mpi
def test_dense_two_ranks_agree_with_one():
    import shutil
    import tempfile
    from mpi4py import MPI
    comm = MPI.COMM_WORLD
    # one folder for both ranks (pytest's tmp_path differs per rank)
    folder = comm.bcast(tempfile.mkdtemp(prefix="lubcontact-mpi-") if comm.rank == 0 else None,
                        root=0)
    path = os.path.join(folder, "dense.data")
    write_dense_data(path, comm=comm)
    comm.Barrier()
    lmp = dense_from_data(path, comm=comm)
    lmp.command("run 0")
    nlocal = lmp.extract_setting("nlocal")
    lmp.close()
    parallel = dense_run_values(path, "on", comm=comm)
    parallel_off = dense_run_values(path, "off", comm=comm)
    # the serial reference on every rank (so that both ranks create the same
    # pair-style instances: the pair's history-fix ID carries a per-process
    # instance count)
    serial = dense_run_values(path, "on", comm=MPI.COMM_SELF)
    failure = None
    try:
        _compare_runs(serial[0], parallel[0], 1e-12, "2 ranks, run 0")
        _compare_runs(serial[1], parallel[1], 1e-9, "2 ranks, after 30 steps")
        _compare_runs(serial[0], parallel_off[0], 1e-12, "2 ranks newton off, run 0")
        _compare_runs(serial[1], parallel_off[1], 1e-9, "2 ranks newton off, after 30 steps")
    except AssertionError as err:
        failure = f"rank {comm.rank}: {err}"
    failures = [f for f in comm.allgather(failure) if f]
    comm.Barrier()
    if comm.rank == 0:
        shutil.rmtree(folder, ignore_errors=True)
    assert comm.allreduce(nlocal) == DENSE_N and 0 < nlocal < DENSE_N
    assert not failures, "\n".join(failures)
