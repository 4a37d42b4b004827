"""python/lubcontact/compare.py on synthetic ensembles with known answers."""

import numpy as np
import pytest

from lubcontact import compare

COLUMNS = ["phase", "strain", "s", "s_l", "s_c", "P", "P_l", "Zc", "Zhmin"]


def write_table(path, offset=0.0, noise=0.0):
    """A reversal table: steady s = 2, P = 4 in the pre-shear; after reversal
    s = 1 + offset (+ noise) at 7 log-spaced strains, other columns constant."""
    post = np.logspace(-5, 0, 7)
    rows = [[1, 0.5, 2.0, 0.2, 1.6, 4.0, 0.4, 2.5, 3.0], [1, 1.0, 2.0, 0.2, 1.6, 4.0, 0.4, 2.5, 3.0]]
    for k, g in enumerate(post):
        rows.append([3, g, 1.0 + offset + noise * (-1) ** k, 0.5, 0.3, 3.0, -0.4, 0.5, 2.0])
    with open(path, "w") as f:
        f.write("# " + " ".join(COLUMNS) + "\n")
        for row in rows:
            f.write(" ".join(repr(float(v)) for v in row) + "\n")


def ensembles(tmp_path, offsets, noises, name):
    d = tmp_path / name
    d.mkdir()
    for seed, (offset, noise) in enumerate(zip(offsets, noises), start=1):
        write_table(d / f"r{seed}.dat", offset, noise)
    return compare.ensemble(compare.load(str(d)))


def test_the_largest_difference_in_reference_standard_errors(tmp_path):
    # reference s / steady s: 0.55 and 0.45 for the two seeds at every point (s = 1 +- 0.1, steady 2)
    ref = ensembles(tmp_path, [0.0, 0.0], [0.1, -0.1], "ref")
    var = ensembles(tmp_path, [0.2, 0.2], [0.1, -0.1], "var")
    c = compare.compare(ref, var)["s"]
    se = np.std([0.55, 0.45], ddof=1) / np.sqrt(2)
    assert c["se_ref"] == pytest.approx(se)
    assert c["z_ref"] == pytest.approx(0.1 / se)
    assert c["paired"] == pytest.approx(0.1) and c["paired_se"] == pytest.approx(0.0, abs=1e-15)
    assert c["within"] == 0 and c["points"] == 7
    # the columns that do not differ
    assert compare.compare(ref, var)["Zc"]["max_abs_diff"] == 0.0
    assert compare.compare(ref, var)["P_l"]["reference"] == pytest.approx(-0.1)


def test_ensembles_must_share_their_output_points(tmp_path):
    ref = ensembles(tmp_path, [0.0, 0.0], [0.1, -0.1], "ref")
    strain, data = ref
    with pytest.raises(ValueError):
        compare.compare(ref, (strain[:-1], data))


def test_a_variant_is_interpolated_onto_the_reference_points(tmp_path):
    d = tmp_path / "var"
    d.mkdir()
    write_table(d / "r1.dat", 0.2)
    write_table(d / "r2.dat", 0.2)
    strain = np.logspace(-5, 0, 13)    # between the variant's own points
    at, data = compare.ensemble(compare.load(str(d)), strain)
    assert np.array_equal(at, strain)
    np.testing.assert_allclose(data["s"][0], 0.6)
    with pytest.raises(ValueError):
        compare.ensemble(compare.load(str(d)), np.logspace(-5, 1, 5))    # beyond its last point
