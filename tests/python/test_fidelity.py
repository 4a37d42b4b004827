"""The fidelity study's runner and tables on synthetic ensembles (no LAMMPS)."""

import os

import numpy as np
import pytest
from scipy import stats

from lubcontact.reversal import fidelity, significance
from lubcontact.reversal.measure import Estimate
from test_convergence import write_ensemble


def study_folder(out, name, finished=(1, 2), **changes):
    """out/<name>/gdot_0.001 with the synthetic realisations, those of `finished`
    with a log that says they ran to their end."""
    folder = write_ensemble(os.path.join(out, name, "gdot_0.001"), **changes)
    for seed in finished:
        with open(os.path.join(folder, f"log.r{seed}"), "w") as f:
            f.write("reversal: done, output in r.dat\n")
    return folder


def rows_of(path):
    """{first cell: [cells]} of the markdown tables in path."""
    rows = {}
    for line in open(path).read().splitlines():
        if line.startswith("| ") and not line.startswith("|---"):
            cells = [c.strip() for c in line.strip("|").split("|")]
            rows.setdefault(cells[0], []).append(cells)
    return rows


def test_tables_mark_what_differs_from_default(tmp_path):
    out = str(tmp_path)
    study_folder(out, "default")
    study_folder(out, "legacy", zc_scale=1.2)
    study_folder(out, "centre", finished=(1,))      # realisation 2 did not finish
    assert fidelity.main(["--no-run", "--out", out]) == 0
    rows = rows_of(os.path.join(out, "fidelity.md"))
    header = rows["variant"][0]
    zc = header.index("Z_c")
    share = header.index("sigma^c / sigma")
    default = rows[fidelity.BY_NAME["default"].label][0]
    legacy = rows[fidelity.BY_NAME["legacy"].label][0]
    centre = rows[fidelity.BY_NAME["centre"].label][0]
    assert default[1] == legacy[1] == "2" and centre[1] == "1"
    # Z_c 20 % up without noise: bold; the contact share is the same: not bold
    assert legacy[zc].startswith("**") and not default[zc].startswith("**")
    assert float(legacy[zc].strip("*").split()[0]) == pytest.approx(float(default[zc].split()[0]) * 1.2)
    assert not legacy[share].startswith("**")
    assert rows["paper"][0][share] == "0.6 ± 0.1"     # report.CRITERIA's
    assert os.path.getsize(os.path.join(out, "fidelity_legacy.png")) > 0


def test_welch_p_values_are_scipys():
    cases = [(Estimate(1.0, 0.1, 4), Estimate(1.3, 0.05, 4)),
             (Estimate(2.0, 0.3, 2), Estimate(1.1, 0.02, 8)),           # unequal n and SE
             (Estimate(-2.1, 0.2, 4, log=True), Estimate(-3.0, 0.1, 3, log=True)),
             (Estimate(0.5, 0.0, 4), Estimate(0.7, 0.1, 4)),            # one SE zero
             (Estimate(5.0, 1.0, 4), Estimate(5.0, 1.0, 4))]
    for a, b in cases:
        expected = stats.ttest_ind_from_stats(a.mean, a.se * np.sqrt(a.n), a.n, b.mean,
                                              b.se * np.sqrt(b.n), b.n, equal_var=False).pvalue
        assert significance.welch(a, b) == pytest.approx(expected, rel=1e-10)
        assert significance.welch(b, a) == pytest.approx(expected, rel=1e-10)
    # both SEs zero: the same means never differ, different ones always do
    assert significance.welch(Estimate(0.25, 0.0, 4), Estimate(0.25, 0.0, 4)) == 1.0
    assert significance.welch(Estimate(0.0, 0.0, 4), Estimate(0.0, 0.0, 2)) == 1.0
    assert significance.welch(Estimate(0.25, 0.0, 4), Estimate(0.5, 0.0, 4)) == 0.0
    # the same to the 3 digits the tables print (strains: as values) count as the same
    assert significance.welch(Estimate(1.0125, 0.0, 4), Estimate(1.0127, 0.0, 4)) == 1.0
    assert significance.welch(Estimate(1.012, 0.0, 4), Estimate(1.015, 0.0, 4)) == 0.0
    assert significance.welch(Estimate(-3.0, 0.0, 4, log=True),
                              Estimate(-3.0002, 0.0, 4, log=True)) == 1.0
    assert significance.welch(Estimate(-3.0, 0.0, 4, log=True),
                              Estimate(-3.01, 0.0, 4, log=True)) == 0.0
    # no test: one realisation on either side, a missing or non-finite value
    assert significance.welch(Estimate(9.0, 0.0, 1), Estimate(1.0, 0.1, 4)) is None
    assert significance.welch(Estimate(1.0, 0.1, 4), Estimate(9.0, 0.0, 1)) is None
    assert significance.welch(Estimate(float("nan"), 0.1, 4), Estimate(1.0, 0.1, 4)) is None
    assert significance.welch(None, Estimate(1.0, 0.1, 4)) is None


def test_holm_steps_down_and_stops():
    # M 4 at 5 %: thresholds 0.0125, 0.0167, 0.025, 0.05 for the sorted p
    # 0.005 and 0.01 are rejected, 0.03 > 0.025 stops it: 0.04 is kept though < 0.05
    assert significance.holm([0.01, 0.04, 0.03, 0.005]) == [True, False, False, True]
    # step-down, not Bonferroni: 0.02 > 0.05 / 3 but <= 0.05 / 2 once 0.011 is rejected
    assert significance.holm([0.02, 0.011, 0.5]) == [True, True, False]
    # ties go together: rejected together ...
    assert significance.holm([0.02, 0.02, 0.001]) == [True, True, True]
    # ... or kept together (0.02 > 0.05 / 3 stops at the first of them)
    assert significance.holm([0.02, 0.02, 0.02, 0.001]) == [False, False, False, True]
    assert significance.holm([0.06]) == [False] and significance.holm([0.05]) == [True]
    assert significance.holm([]) == []
    assert significance.holm([0.01, 0.02], rate=0.01) == [False, False]
    assert significance.TWO_SIGMA_RATE == pytest.approx(0.0455, abs=1e-4)


def test_driver_command_puts_the_variant_after_the_base():
    variant = fidelity.BY_NAME["n2000"]
    words = fidelity.driver_command(variant, "OUT", 2)
    assert words[1:3] == ["-m", "lubcontact.reversal"]
    base_end = 3 + len(fidelity.BASE)
    assert words[3:base_end] == fidelity.BASE
    assert words[base_end:base_end + len(variant.args)] == variant.args
    assert words[-5:] == ["--jobs", "2", "--resume", "--out", os.path.join("OUT", "n2000")]
    # every variant's name is unique and its folder a plain name
    names = [v.name for v in fidelity.VARIANTS]
    assert len(set(names)) == len(names) and all(os.sep not in n for n in names)
    assert all(n in fidelity.BY_NAME for names in fidelity.FIGURES.values() for n in names)
