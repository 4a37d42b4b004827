"""The fidelity study's runner and tables on synthetic ensembles (no LAMMPS)."""

import os
import re

import numpy as np
import pytest
from scipy import stats

from lubcontact.reversal import fidelity, significance
from lubcontact.reversal.measure import Estimate
from conftest import rows_of
from test_convergence import write_ensemble
from test_reversal import synthetic_reversal


def study_folder(out, name, finished=(1, 2), **changes):
    """out/<name>/gdot_0.001 with the synthetic realisations, those of `finished`
    with a log that says they ran to their end."""
    folder = write_ensemble(os.path.join(out, name, "gdot_0.001"), **changes)
    for seed in finished:
        with open(os.path.join(folder, f"log.r{seed}"), "w") as f:
            f.write("reversal: done, output in r.dat\n")
    return folder


def test_tables_mark_what_differs_from_default(tmp_path):
    out = str(tmp_path)
    study_folder(out, "default")
    study_folder(out, "legacy", zc_scale=1.2)
    # realisation 2 did not finish: one realisation, Z_c 20 % up, never bold
    study_folder(out, "centre", finished=(1,), zc_scale=1.2)
    # a sigma^l spike at the first point (the same in both realisations)
    study_folder(out, "stokes", transient=1.0)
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
    assert centre[zc] == "1.8"                          # one realisation: its value
    assert os.path.getsize(os.path.join(out, "fidelity_legacy.png")) > 0
    text = open(os.path.join(out, "fidelity.md")).read()
    titles = [line[3:] for line in text.splitlines() if line.startswith("## ")]
    assert titles == ["Steady state and rest", "After reversal",
                      "After reversal, over the steady total stress", "Surge by window start"]
    # the header's counts: Holm's flags are the bold cells
    m, flags, old = map(int, re.search(r"M = (\d+) cells; Holm flags (\d+)\. The former rule "
                                       r"\(.*?\) would flag (\d+)", text).groups())
    assert flags == text.count("| **") and flags >= 1 and m >= flags
    stokes = rows[fidelity.BY_NAME["stokes"].label]
    default = rows[fidelity.BY_NAME["default"].label]     # its row in every table
    heading = dict(zip(("steady", "reversal", "over_s", "surge"), rows["variant"]))
    # after reversal: the spike moves sigma^l(1e-5) and the true maximum to strain 1e-5,
    # not the window's peak (at 1e-3 in both); no window peak at the window's edge
    rev = dict(zip(heading["reversal"], stokes[1]))
    assert rev["sigma^l(1e-5) / steady"] == f"**{(0.4 + np.exp(-1)) / 0.4:.3g} ± 0**"
    assert rev["sigma^l maximum (all strains) / steady"].startswith("**1.92 ± 0")
    strains = [c for h, c in zip(heading["reversal"], stokes[1]) if h == "its strain"]
    assert strains[0] == "0.00093 ± 0 dec" and strains[1] == "**1e-05 ± 0 dec**"
    assert rev["that peak at the window's first point (share)"] == "0 ± 0"
    # over sigma_bar (1 here): sigma^l itself
    over_s = dict(zip(heading["over_s"], stokes[2]))
    assert over_s["sigma^l(1e-5) / sigma_bar"] == f"**{0.4 + np.exp(-1):.3g} ± 0**"
    assert over_s["sigma^l maximum (all strains) / sigma_bar"] == f"**{0.4 + np.exp(-1):.3g} ± 0**"
    bump = synthetic_reversal()[2]
    assert dict(zip(heading["over_s"], default[2]))["sigma^l maximum (all strains) / sigma_bar"] \
        == f"{0.4 + 0.3 * np.max(bump):.3g} ± 0"
    # the surge by window start: the bump at 1e-3 (0.7) counts from 1e-4 and 2e-4 only;
    # the spike (0.77 at 1e-5) takes both: a deterministic difference, bold
    assert heading["surge"][2:] == ["from 1e-4", "from 2e-4 (the verdict's)", "from 5e-4",
                                    "from 1e-3"]
    assert default[3][2:] == ["1 ± 0", "1 ± 0", "0 ± 0", "0 ± 0"]
    assert stokes[3][2:] == ["**0 ± 0**", "**0 ± 0**", "0 ± 0", "0 ± 0"]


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


def test_holm_flags_fewer_than_two_standard_errors_over_a_family():
    """In x, 20 variants 3 SE off default (the former rule and an uncorrected 5 % test
    flag them all, Holm at M 42 none of them) and one 10 SE off; in y, every variant the
    same as default with zero errors; and one variant of one realisation far off."""
    default = {"x": Estimate(1.0, 0.1, 4), "y": Estimate(0.5, 0.0, 4)}
    measured = {"default": default}
    for k in range(20):
        measured[f"v{k}"] = {"x": Estimate(1.0 + 3 * np.hypot(0.1, 0.1), 0.1, 4),
                             "y": Estimate(0.5, 0.0, 4)}
    measured["far"] = {"x": Estimate(1.0 + 10 * np.hypot(0.1, 0.1), 0.1, 4),
                       "y": Estimate(0.5, 0.0, 4)}
    measured["one"] = {"x": Estimate(9.0, 0.0, 1), "y": Estimate(7.0, 0.0, 1)}
    for est in measured.values():               # the tables' n column
        est["s_bar"] = Estimate(1.0, 0.0, est["x"].n)
    rows = [("x", "x", ""), ("y", "y", "")]
    tested = fidelity.family(measured, [("t", rows), ("again", rows[:1])])
    assert len(tested) == 42                   # 21 variants x 2 quantities; not "one"
    assert tested[("v0", "y")] == 1.0 and ("one", "x") not in tested
    bold = fidelity.flagged(tested)
    assert bold == {("far", "x")}
    text = " ".join(fidelity.rule_lines(measured, tested, bold))
    assert "M = 42 cells; Holm flags 1." in text
    assert "would flag 21; chance alone would make about 0.046 M = 2 such flags" in text
    lines = fidelity.table_lines(measured, rows, {n: n for n in measured}, bold)
    cells = {line.split(" | ")[0][2:]: line.split(" | ") for line in lines}
    assert cells["far"][2].startswith("**") and not cells["v0"][2].startswith("**")
    assert cells["one"][2] == "9" and cells["one"][3] == "7 |"    # no SE, never bold
    assert "paper" not in cells                # no paper values: no paper row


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
