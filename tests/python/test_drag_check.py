"""The comparison of python/lubcontact/drag_check.py on synthetic tables with
known answers (the runs themselves are in.reversal's, tested elsewhere)."""

import numpy as np
import pytest

from lubcontact import drag_check
from lubcontact.reversal.protocol import ETA_F


def synthetic(steady_s, plateau, dip):
    """A reversal table: steady stress steady_s (a tenth of it lubrication, half
    contact) in the pre-shear, none in the rest, sigma^l at plateau x steady over
    3e-4..1e-2 after reversal, and a total-stress minimum of dip x steady at strain 0.2."""
    pre = np.linspace(0.1, 1.5, 20)
    rest = np.zeros(3)
    post = np.logspace(-5, 0, 31)
    phase = np.r_[np.ones(len(pre)), 2 * np.ones(len(rest)), 3 * np.ones(len(post))]
    window = (post >= 3e-4) & (post <= 1e-2)
    s_post = steady_s * (1 - (1 - dip) * np.exp(-((np.log10(post) - np.log10(0.2)) / 0.3) ** 2))
    ones = np.ones(len(phase))      # the deck's other columns, which the measurement reads
    others = {c: ones for c in ("s_lo", "s_lc", "s_r", "P", "P_l", "P_c", "Zc", "Zhmin", "A_xy", "h")}
    return {**others, "phase": phase, "strain": np.r_[pre, 0.1 * (1 + np.arange(3)), post],
            "s": np.r_[steady_s * np.ones(len(pre)), rest, s_post],
            "s_l": np.r_[0.1 * steady_s * np.ones(len(pre)), rest,
                         np.where(window, plateau, 1.0) * 0.1 * steady_s],
            "s_c": np.r_[0.5 * steady_s * np.ones(len(pre)), rest, 0.5 * s_post]}


def test_realisation_summary_reads_the_compared_quantities():
    rate = 0.003
    summary = drag_check.realisation_summary(synthetic(3.0 * ETA_F * rate, 2.5, 0.3), rate)
    assert summary["eta_r"] == pytest.approx(3.0)
    assert summary["contact_share"] == pytest.approx(0.5)
    assert summary["plateau"] == pytest.approx(2.5)
    assert summary["sigma_min"] == pytest.approx(0.3, abs=0.01)
    assert summary["sigma_min_strain"] == pytest.approx(0.2, rel=0.2)
    # a table without the drag's stress (an older deck's) has none of its numbers
    assert np.isnan(summary["eta_r_with_drag"]) and np.isnan(summary["sigma_min_with_drag"])


def test_the_drag_stress_is_added_to_the_pair_stress():
    rate, S = 0.003, 3.0 * ETA_F * 0.003
    table = synthetic(S, 2.5, 0.3)
    table["s_d"] = np.where(table["phase"] == 2, 0.0, 0.1 * S)
    summary = drag_check.realisation_summary(table, rate)
    assert summary["eta_r"] == pytest.approx(3.0)
    assert summary["eta_r_with_drag"] == pytest.approx(3.3)
    assert summary["s_d_share"] == pytest.approx(0.1)
    assert summary["sigma_min_with_drag"] == pytest.approx(0.4 / 1.1, abs=0.01)
    # without the drag its stress is 0: no relative change to divide by
    without = [dict(summary, s_d_share=0.0) for _ in range(2)]
    lines = drag_check.report_lines("case", 2, drag_check.compare(without, [summary] * 2))
    row = next(line for line in lines if line.startswith("| steady drag stress"))
    assert row.endswith("| - |") and "+0.1 ± 0" in row


def test_compare_gives_means_standard_errors_and_differences():
    without = [dict(eta_r=v, contact_share=0.8, plateau=2.0, sigma_min=0.3, sigma_min_strain=0.2)
               for v in (30.0, 32.0, 34.0, 36.0)]
    with_drag = [dict(w, eta_r=w["eta_r"] + 6.0) for w in without]
    c = drag_check.compare(without, with_drag)
    m0, e0, m1, e1, d, ed = c["eta_r"]
    assert (m0, m1, d) == pytest.approx((33.0, 39.0, 6.0))
    assert e0 == pytest.approx(np.std([30, 32, 34, 36], ddof=1) / 2)
    assert ed == pytest.approx(np.hypot(e0, e1))
    assert c["plateau"][4] == 0.0 and c["plateau"][5] == 0.0
    lines = drag_check.report_lines("case", 4, c)
    assert any("+6 ± " in line and "+18.2 ± " in line for line in lines)
