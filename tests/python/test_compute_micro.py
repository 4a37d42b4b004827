"""compute lubcontact/micro against an independent NumPy evaluation.

Entries of the global vector (1-based, as in c_ID[k]):
  1 Z_c, 2 Z_hmin, 3 Z, 4-9 A (xx yy zz xy xz yz), 10-15 A_c, 16 <h>,
  17 <|V_n|>, 18 <|V_t|>, 19 opening pairs, 20 closing pairs,
  21-23 principal values of A (largest first), 24 angle of A's major axis in
  the xy plane (degrees, in (-90, 90]).
With 'pdf lo hi nbins' a global array nbins x 3: bin centre, PDF, count.

The pair records (geometry, relative velocities, contact forces) come from
the NumPy reference in test_compute_stress.py.
"""

import math

import numpy as np
import pytest

from conftest import coeff_line, fmt, new_lammps, place_spheres
from test_compute_stress import (CLUSTER_COEFFS, DENSE_COEFFS, DENSE_FC_MIN, DENSE_PDF,
                                 HIST_STEPS, assert_close, cluster_commands, dense_data,
                                 dense_one_step, global_array, global_vector, reference_records,
                                 run_cluster)

__all__ = ["dense_data"]    # the module-scoped fixture, shared with the stress tests

Z_C, Z_HMIN, Z_ALL = 0, 1, 2
FABRIC = slice(3, 9)
FABRIC_C = slice(9, 15)
MEAN_H, MEAN_VN, MEAN_VT, N_OPEN, N_CLOSE = 15, 16, 17, 18, 19
PRINCIPAL = slice(20, 23)
ANGLE = 23
NENTRY = 24


def _fabric(normals):
    """<n n> - I/3 as xx yy zz xy xz yz (zeros when there are no pairs)."""
    if len(normals) == 0:
        return np.zeros(6)
    nn = np.mean([np.outer(n, n) for n in normals], axis=0) - np.eye(3) / 3.0
    return np.array([nn[0, 0], nn[1, 1], nn[2, 2], nn[0, 1], nn[0, 2], nn[1, 2]])


def _principal_and_angle(a):
    m = np.array([[a[0], a[3], a[4]], [a[3], a[1], a[5]], [a[4], a[5], a[2]]])
    values, vectors = np.linalg.eigh(m)
    major = vectors[:, np.argmax(values)]
    angle = math.degrees(math.atan2(major[1], major[0]))
    if angle > 90.0:
        angle -= 180.0
    if angle <= -90.0:
        angle += 180.0
    return np.sort(values)[::-1], angle


def contact_stress(record, volume):
    """|r| |F^c| / V of a pair: the stress that stress_min compares with."""
    return (np.linalg.norm(record["delta"]) * np.linalg.norm(record["f_con_n"] + record["f_con_t"])
            / volume)


def micro_vector(records, natoms, fc_min, h_min, group=None, stress_min=0.0, volume=1.0):
    """Expected global vector of compute lubcontact/micro."""
    if group is not None:
        records = [r for r in records if r["i"] in group and r["j"] in group]
    npairs = len(records)
    counted = [r for r in records
               if r["h"] < 0.0 and np.linalg.norm(r["f_con_n"] + r["f_con_t"]) > fc_min
               and contact_stress(r, volume) > stress_min]
    out = np.zeros(NENTRY)
    out[Z_C] = 2.0 * len(counted) / natoms
    out[Z_HMIN] = 2.0 * sum(r["h"] < h_min for r in records) / natoms
    out[Z_ALL] = 2.0 * npairs / natoms
    out[FABRIC] = _fabric([r["n"] for r in records])
    out[FABRIC_C] = _fabric([r["n"] for r in counted])
    if npairs:
        out[MEAN_H] = np.mean([r["h"] for r in records])
        out[MEAN_VN] = np.mean([abs(r["vn"]) for r in records])
        out[MEAN_VT] = np.mean([np.linalg.norm(r["dvt"]) for r in records])
        out[PRINCIPAL], out[ANGLE] = _principal_and_angle(out[FABRIC])
    out[N_OPEN] = sum(r["vn"] > 0.0 for r in records)
    out[N_CLOSE] = sum(r["vn"] <= 0.0 for r in records)
    return out


def pdf_array(records, lo, hi, nbins, group=None):
    """Expected PDF(h) array: bin centre, count / (in-range count * width), count."""
    if group is not None:
        records = [r for r in records if r["i"] in group and r["j"] in group]
    width = (hi - lo) / nbins
    counts = np.zeros(nbins)
    for r in records:
        if lo <= r["h"] < hi:
            counts[min(int(math.floor((r["h"] - lo) / width)), nbins - 1)] += 1
    total = counts.sum()
    pdf = counts / (total * width) if total > 0 else np.zeros(nbins)
    centres = lo + (np.arange(nbins) + 0.5) * width
    return np.column_stack([centres, pdf, counts])


# contact forces of the cluster: 1-2 about 80 (normal) and 81.6 with its
# capped tangential part after HIST_STEPS steps, 2-4 about 200
CLUSTER_MICRO = [
    "compute M0 all lubcontact/micro",
    "compute M81 all lubcontact/micro fc_min 81.0",
    "compute M100 all lubcontact/micro fc_min 100 pdf -0.02 0.05 5",
    "compute M1k all lubcontact/micro fc_min 1000 pdf 0.0 0.021 3",
]
CLUSTER_FC_MIN = {"M0": 0.0, "M81": 81.0, "M100": 100.0, "M1k": 1000.0}
# bin edges kept away from the gaps (-0.01, -0.004, 0.0012, 0.01): with newton
# off a pair across a boundary is binned from both sides with weight 1/2
CLUSTER_PDF = {"M100": (-0.02, 0.05, 5), "M1k": (0.0, 0.021, 3)}


@pytest.mark.parametrize("tilted", [False, True], ids=["orthogonal", "tilted"])
@pytest.mark.parametrize("newton", ["on", "off"])
@pytest.mark.parametrize("steps", [0, HIST_STEPS])
def test_cluster_every_entry(tilted, newton, steps):
    lmp, xw, d, v, w, mass, cell = run_cluster(tilted, newton, steps, CLUSTER_MICRO)
    actual = {cid: global_vector(lmp, cid) for cid in CLUSTER_FC_MIN}
    arrays = {cid: global_array(lmp, cid) for cid in CLUSTER_PDF}
    lmp.close()
    recs = reference_records(xw, v, w, d / 2, cell, CLUSTER_COEFFS, history_steps=steps)
    h_min = CLUSTER_COEFFS["h_min"]
    for cid, fc_min in CLUSTER_FC_MIN.items():
        expected = micro_vector(recs, 6, fc_min, h_min)
        assert actual[cid].shape == (NENTRY,)
        assert_close(actual[cid], expected, rtol=1e-11, floor=1e-14, what=cid)
    # the thresholds really select: all contacts, the tangential part decides, one, none
    assert actual["M0"][Z_C] == pytest.approx(2 * 2 / 6)
    assert actual["M81"][Z_C] == pytest.approx((2 if steps else 1) * 2 / 6)
    assert actual["M100"][Z_C] == pytest.approx(2 / 6)
    assert actual["M1k"][Z_C] == 0.0 and np.all(actual["M1k"][FABRIC_C] == 0.0)
    assert actual["M0"][Z_HMIN] == pytest.approx(3 * 2 / 6)    # two contacts and 1-3
    assert actual["M0"][Z_ALL] == pytest.approx(4 * 2 / 6)     # 4-6 is beyond h_max
    assert actual["M0"][N_OPEN] > 0 and actual["M0"][N_CLOSE] > 0
    for cid, (lo, hi, nbins) in CLUSTER_PDF.items():
        assert arrays[cid].shape == (nbins, 3)
        assert_close(arrays[cid], pdf_array(recs, lo, hi, nbins), rtol=1e-12, what=cid + " pdf")
    # the PDF integrates to one over its range
    for cid, (lo, hi, nbins) in CLUSTER_PDF.items():
        assert np.sum(arrays[cid][:, 1]) * (hi - lo) / nbins == pytest.approx(1.0)


@pytest.mark.parametrize("tilted", [False, True], ids=["orthogonal", "tilted"])
def test_cluster_stress_min_counts_contacts_above_a_stress(tilted):
    # Ness & Sun's threshold: a contact counts if |r| |F| / V exceeds it;
    # between the cluster's two contacts' stresses it keeps one of them, as a
    # number and as an equal-style variable (evaluated at each pass)
    _, xw, d, v, w, _, cell = cluster_commands(tilted, "on")
    recs = reference_records(xw, v, w, d / 2, cell, CLUSTER_COEFFS, history_steps=HIST_STEPS)
    volume = abs(np.linalg.det(cell))
    low, high = sorted(contact_stress(r, volume) for r in recs if r["h"] < 0)
    middle = math.sqrt(low * high)
    lmp, *_ = run_cluster(tilted, "on", HIST_STEPS,
                          [f"compute MS all lubcontact/micro stress_min {middle!r}",
                           f"variable s equal {middle!r}",
                           "compute MV all lubcontact/micro stress_min v_s",
                           "compute MB all lubcontact/micro stress_min v_s fc_min 1000"])
    by_number, by_variable = global_vector(lmp, "MS"), global_vector(lmp, "MV")
    both = global_vector(lmp, "MB")
    lmp.command(f"variable s equal {0.5 * low!r}")
    lmp.command("run 0")
    lowered = global_vector(lmp, "MV")
    lmp.close()
    h_min = CLUSTER_COEFFS["h_min"]
    expected = micro_vector(recs, 6, 0.0, h_min, stress_min=middle, volume=volume)
    assert_close(by_number, expected, rtol=1e-11, floor=1e-14, what="stress_min number")
    assert np.array_equal(by_variable, by_number)
    assert by_number[Z_C] == pytest.approx(2 / 6)
    assert both[Z_C] == 0.0                      # and fc_min still applies
    assert lowered[Z_C] == pytest.approx(2 * 2 / 6)    # the variable's new value


def test_cluster_group_counts_and_normalisation():
    # atoms 1 2 3 5 (1-based): pairs 1-2, 1-3, 3-5; 2-4 leaves the group
    lmp, xw, d, v, w, mass, cell = run_cluster(
        True, "off", HIST_STEPS, ["group g id 1 2 3 5",
                                  "compute M g lubcontact/micro pdf -0.02 0.05 5"])
    actual = global_vector(lmp, "M")
    pdf = global_array(lmp, "M")
    lmp.close()
    recs = reference_records(xw, v, w, d / 2, cell, CLUSTER_COEFFS, history_steps=HIST_STEPS)
    group = {0, 1, 2, 4}
    expected = micro_vector(recs, 4, 0.0, CLUSTER_COEFFS["h_min"], group=group)
    assert_close(actual, expected, rtol=1e-11, floor=1e-14, what="group g")
    assert actual[Z_ALL] == pytest.approx(2 * 3 / 4)    # 3 pairs, 4 atoms in the group
    assert_close(pdf, pdf_array(recs, -0.02, 0.05, 5, group=group), rtol=1e-12, what="group pdf")


@pytest.mark.parametrize("theta, axis", [(30.0, 30.0), (45.0, 45.0), (120.0, -60.0),
                                         (-150.0, 30.0)])
def test_aligned_pairs_give_the_analytic_fabric(theta, axis):
    """Three spheres in a row along angle theta in the xy plane, gaps 0.01 and
    0.02, at rest: A = n n - I/3 exactly, |A_xy| = 0.5 at 45 degrees."""
    n = np.array([math.cos(math.radians(theta)), math.sin(math.radians(theta)), 0.0])
    centre = np.array([4.0, 4.0, 4.0])
    x = [centre, centre + n * 1.01, centre + n * 2.03]
    cmds = ["units lj", "atom_style sphere", "atom_modify map array", "boundary p p p",
            "comm_modify vel yes", "region box block 0 8 0 8 0 8", "create_box 1 box"]
    for k, xk in enumerate(x):
        cmds.append("create_atoms 1 single " + " ".join(fmt(c) for c in xk) + " units box")
    cmds += ["set group all diameter 1.0 density 1.0",
             "pair_style lubcontact estimate no",
             "pair_coeff * * 0.1 0.001 0.05 20000.0 5714.285714 0.2 0.0",
             "compute M all lubcontact/micro", "run 0"]
    lmp = new_lammps()
    lmp.commands_list(cmds)
    actual = global_vector(lmp, "M")
    lmp.close()
    c, s = n[0], n[1]
    np.testing.assert_allclose(actual[FABRIC], [c * c - 1 / 3, s * s - 1 / 3, -1 / 3, c * s, 0, 0],
                               atol=1e-14)
    np.testing.assert_allclose(actual[PRINCIPAL], [2 / 3, -1 / 3, -1 / 3], atol=1e-12)
    assert actual[ANGLE] == pytest.approx(axis, abs=1e-9)
    assert actual[Z_ALL] == pytest.approx(4 / 3)
    assert actual[Z_C] == 0.0 and actual[Z_HMIN] == 0.0
    assert actual[MEAN_H] == pytest.approx(0.015, abs=1e-12)
    assert actual[MEAN_VN] == 0.0 and actual[MEAN_VT] == 0.0
    assert actual[N_OPEN] == 0.0 and actual[N_CLOSE] == 2.0    # dh/dt = 0 counts as closing
    if theta == 45.0:
        assert actual[6] == pytest.approx(0.5)


def test_no_pairs_gives_zeros():
    cmds = ["units lj", "atom_style sphere", "atom_modify map array", "boundary p p p",
            "comm_modify vel yes", "region box block 0 8 0 8 0 8", "create_box 1 box",
            "create_atoms 1 single 2 2 2 units box", "create_atoms 1 single 5 5 5 units box",
            "set group all diameter 1.0 density 1.0", "pair_style lubcontact estimate no",
            "pair_coeff * * 0.1 0.001 0.05 20000.0 5714.285714 0.2 0.0",
            "compute M all lubcontact/micro pdf 0 0.05 5", "run 0"]
    lmp = new_lammps()
    lmp.commands_list(cmds)
    actual = global_vector(lmp, "M")
    pdf = global_array(lmp, "M")
    lmp.close()
    assert np.all(actual == 0.0)
    np.testing.assert_allclose(pdf[:, 0], [0.005, 0.015, 0.025, 0.035, 0.045])
    assert np.all(pdf[:, 1:] == 0.0)


def test_dense_sheared_step_every_entry_against_numpy(dense_data):
    lmp, st = dense_one_step(dense_data)
    actual = global_vector(lmp, "M")
    pdf = global_array(lmp, "M")
    lmp.close()
    recs = reference_records(st["x"], st["v"], st["omega"], st["radius"], st["cell"],
                             DENSE_COEFFS, history_steps=1, xy_rate=st["xy_rate"])
    expected = micro_vector(recs, len(st["x"]), DENSE_FC_MIN, DENSE_COEFFS["h_min"])
    assert_close(actual, expected, rtol=1e-10, floor=1e-13, what="dense micro")
    assert_close(pdf, pdf_array(recs, *DENSE_PDF), rtol=1e-12, what="dense pdf")
    # the threshold splits the contacts of this state
    ncontacts = sum(r["h"] < 0 for r in recs)
    assert 0 < actual[Z_C] * len(st["x"]) / 2 < ncontacts
    assert actual[Z_HMIN] > actual[Z_C] and actual[N_OPEN] > 0 and actual[N_CLOSE] > 0


def test_gap_scale_diameter_moves_what_counts_as_within_h_min_and_h_max():
    # spheres of diameter 1.4: with gap_scale diameter h_min 1.4e-3 and h_max
    # 0.07, so the pair at gap 1.2e-3 is within h_min and the one at 0.06
    # within h_max; as lengths (1e-3, 0.05) neither is
    d = 1.4
    spheres = [dict(x=(0.0, 0.0, 0.0), d=d), dict(x=(d + 1.2e-3, 0.0, 0.0), d=d),
               dict(x=(0.0, 5.0, 0.0), d=d), dict(x=(d + 0.06, 5.0, 0.0), d=d)]
    counts = {}
    for scale in ("absolute", "diameter"):
        lmp = new_lammps()
        place_spheres(lmp, spheres, pair_style=f"pair_style lubcontact gap_scale {scale}",
                      pair_coeff=coeff_line((0.1, 1e-3, 0.05, 2e4, 5714.3, 0.2, 0.0)))
        lmp.commands_list(["compute m all lubcontact/micro", "thermo_style custom step c_m[1]",
                           "run 0"])
        counts[scale] = global_vector(lmp, "m")[[Z_HMIN, Z_ALL]]
        lmp.close()
    np.testing.assert_allclose(counts["absolute"], [0.0, 2 / 4])
    np.testing.assert_allclose(counts["diameter"], [2 / 4, 4 / 4])
