"""Shear-reversal analysis on synthetic data, and a tiny end-to-end protocol run."""

import os
import re
import subprocess
import sys

import numpy as np
import pytest

from conftest import EXAMPLES, subprocess_env
from lubcontact import analysis, reversal


def synthetic_table(offset=0.0):
    phase = np.array([1] * 4 + [2] * 2 + [3] * 5, dtype=float)
    strain = np.array([0.5, 1.0, 1.5, 2.0, 0.5, 1.0, 1e-4, 1e-3, 1e-2, 1e-1, 1.0])
    s = np.array([1.0, 2.0, 3.0, 5.0, 0.1, 0.0, 1.0, 4.0, 2.0, 0.5, 3.0]) + offset
    return {"phase": phase, "strain": strain, "s": s}


def test_read_table_round_trip(tmp_path):
    path = tmp_path / "r.dat"
    path.write_text("# phase strain s\n1 0.5 2.0\n3 1e-5 -1.5\n")
    table = analysis.read_table(str(path))
    assert list(table) == ["phase", "strain", "s"]
    np.testing.assert_array_equal(table["s"], [2.0, -1.5])


def test_read_table_rejects_header_mismatch(tmp_path):
    path = tmp_path / "r.dat"
    path.write_text("# phase strain\n1 0.5 2.0\n")
    with pytest.raises(ValueError, match="columns"):
        analysis.read_table(str(path))


def test_average_tables_mean_and_standard_error():
    mean, sem = analysis.average_tables([synthetic_table(0.0), synthetic_table(2.0)])
    np.testing.assert_allclose(mean["s"], synthetic_table(1.0)["s"])
    # two samples a, a+2: std (ddof 1) = sqrt(2), sem = 1
    np.testing.assert_allclose(sem["s"], np.ones(11))


def test_standard_error_of_samples_along_an_axis():
    np.testing.assert_allclose(analysis.standard_error([[1.0, 2.0], [3.0, 6.0]]),
                               [1.0, 2.0])            # std (ddof 1) sqrt(2) a, over sqrt(2)
    assert analysis.standard_error([1.0, 2.0, 3.0, 6.0]) == pytest.approx(np.std([1, 2, 3, 6], ddof=1) / 2)
    np.testing.assert_array_equal(analysis.standard_error([[4.0, 5.0]]), [0.0, 0.0])   # one sample


def test_average_tables_refuses_different_points():
    other = synthetic_table()
    other["strain"] = other["strain"] * 2
    with pytest.raises(ValueError, match="different output points"):
        analysis.average_tables([synthetic_table(), other])


def test_steady_mean_uses_the_end_of_the_preshear():
    assert analysis.steady_mean(synthetic_table(), "s", fraction=0.5) == pytest.approx(4.0)


def test_paper_time_axis():
    t = analysis.paper_time(synthetic_table(), pre_strain=2.0, rest_strain=1.0)
    np.testing.assert_allclose(t[:4], [-2.5, -2.0, -1.5, -1.0])
    np.testing.assert_allclose(t[4:6], [-0.5, 0.0])
    np.testing.assert_allclose(t[6:], [1e-4, 1e-3, 1e-2, 1e-1, 1.0])


def test_peak_minimum_and_value_at_after_reversal():
    rev = analysis.reversed_phase(synthetic_table())
    assert analysis.peak(rev["strain"], rev["s"]) == (1e-3, 4.0)
    assert analysis.peak(rev["strain"], rev["s"], lo=1e-2) == (1.0, 3.0)
    assert analysis.minimum(rev["strain"], rev["s"], lo=1e-3) == (1e-1, 0.5)
    assert analysis.value_at(rev["strain"], rev["s"], 1.2e-2) == 2.0
    with pytest.raises(ValueError):
        analysis.peak(rev["strain"], rev["s"], lo=10.0)


def synthetic_reversal(contact=0.6):
    """A made-up ensemble mean with the paper's shapes at known strains; contact: the
    steady contact share of the shear stress."""
    pre = np.linspace(0.1, 2.0, 20)
    rest = np.linspace(0.05, 0.5, 10)
    post = np.logspace(-5, np.log10(3.0), 40)
    n1, n2, n3 = len(pre), len(rest), len(post)
    table = {"phase": np.r_[np.ones(n1), 2 * np.ones(n2), 3 * np.ones(n3)],
             "strain": np.r_[pre, rest, post]}
    bump = np.exp(-((np.log10(post) + 3.0) / 0.5) ** 2)           # peak at 1e-3
    dip = np.exp(-((np.log10(post) + 2.0) / 0.4) ** 2)            # minimum near 1e-2
    recovery = 1.0 - np.exp(-post / 0.5)
    table.update(
        s=np.r_[np.ones(n1), np.zeros(n2), 0.4 + 0.5 * bump + 0.6 * recovery - 0.2 * dip],
        s_l=np.r_[0.4 * np.ones(n1), np.zeros(n2), 0.4 + 0.3 * bump],
        s_c=np.r_[contact * np.ones(n1), np.zeros(n2), 0.6 * recovery],
        s_lo=np.r_[0.2 * np.ones(n1), np.zeros(n3 + n2)], s_lc=np.r_[0.2 * np.ones(n1), np.zeros(n3 + n2)],
        P=np.r_[np.ones(n1), np.zeros(n2 + n3)], P_c=np.r_[0.9 * np.ones(n1), np.zeros(n2 + n3)],
        P_l=np.r_[0.1 * np.ones(n1), np.zeros(n2), -0.2 * bump],
        Zc=np.r_[1.5 * np.ones(n1), np.linspace(1.5, 0.05, n2), 1.5 * recovery],
        Zhmin=np.r_[2.0 * np.ones(n1 + n2), 2.0 - dip],
        A_xy=np.r_[-0.02 * np.ones(n1 + n2), -0.02 + 0.04 * recovery],
        s_r=np.r_[0.3 * np.ones(n1), np.zeros(n2 + n3)],
        h=np.r_[0.006 * np.ones(n1), np.linspace(0.006, 0.008, n2), 0.006 * np.ones(n3)])
    return table, post, bump, dip, (n1, n2, n3)


def test_measurements_find_the_shapes_of_a_synthetic_reversal():
    table, post, bump, dip, (n1, n2, n3) = synthetic_reversal()
    m = reversal.measurements(table, settings=None)
    assert m["contact_share"] == pytest.approx(0.6)
    assert m["s_l_peak_strain"] == pytest.approx(1e-3, rel=0.35)
    assert m["s_l_peak"] / m["s_l_steady"] == pytest.approx(1.75, rel=0.02)
    assert m["Zhmin_min_strain"] == pytest.approx(1e-2, rel=0.35)
    assert m["P_l_min"] < 0
    assert m["Zc_end_rest"] == pytest.approx(0.05)
    # A_12 = -0.02 + 0.04 (1 - exp(-g/0.5)) crosses zero at g = 0.5 ln 2
    assert m["A_xy_sign_change_strain"] == pytest.approx(0.5 * np.log(2), rel=0.05)
    assert m["rep_ratio"] == pytest.approx(0.5)
    assert m["s_l_surge"]
    # a sigma^l that only decays from a transient before 2e-4 has no surge
    table["s_l"] = np.r_[0.4 * np.ones(n1), np.zeros(n2), 0.4 + 3.0 * np.exp(-post / 1e-4)]
    assert not reversal.measurements(table, settings=None)["s_l_surge"]
    # nor one that holds from the start at a plateau it barely exceeds later
    table["s_l"] = np.r_[0.4 * np.ones(n1), np.zeros(n2), 0.9 + 0.01 * bump]
    assert not reversal.measurements(table, settings=None)["s_l_surge"]
    assert m["h_steady"] == pytest.approx(0.006)
    assert m["h_end_rest"] == pytest.approx(0.008)
    assert m["s_end_share"] == pytest.approx(0.4 + 0.6 * (1 - np.exp(-6.0)) + 0.5 * bump[-1] - 0.2 * dip[-1])


def test_the_true_maximum_the_window_edge_and_the_surge_by_window_start():
    table, post, bump, _, (n1, n2, _) = synthetic_reversal()
    m = reversal.measurements(table, settings=None)
    # the bump at 1e-3 is both the window's maximum and the true one, inside the window
    assert m["s_l_max_strain"] == m["s_l_peak_strain"] == pytest.approx(1e-3, rel=0.35)
    assert m["s_l_max_ratio"] == m["s_l_peak_ratio"] == pytest.approx(0.7 / 0.4, rel=0.02)
    assert m["s_l_peak_at_window_start"] == 0.0
    # the verdict for each start: the bump (0.4 + 0.3 exp(-(log10(g) + 3)^2 / 0.25)) is
    # 20 % above all before 1e-4 and 2e-4, not above what it has reached by 5e-4 and 1e-3
    assert [m["s_l_surge_from_" + s] for s in reversal.measure.SURGE_STARTS] == \
        [True, True, False, False]
    assert m["s_l_surge_from_2e-4"] == m["s_l_surge"]      # SURGE_WINDOW's verdict
    # a decay from the first point: the true maximum there, the window's at its edge
    table["s_l"] = np.r_[0.4 * np.ones(n1), np.zeros(n2), 0.4 + 3.0 * np.exp(-post / 1e-4)]
    m = reversal.measurements(table, settings=None)
    assert m["s_l_max_strain"] == post[0] == pytest.approx(1e-5)
    assert m["s_l_max_ratio"] == pytest.approx((0.4 + 3.0 * np.exp(-0.1)) / 0.4)
    first = post[post >= reversal.measure.SURGE_WINDOW[0]][0]
    assert m["s_l_peak_strain"] == first and m["s_l_peak_at_window_start"] == 1.0
    assert m["s_l_peak_ratio"] < m["s_l_max_ratio"]
    assert not any(m["s_l_surge_from_" + s] for s in reversal.measure.SURGE_STARTS)


def test_the_transient_over_the_steady_total_stress():
    table, post, bump, _, (n1, n2, _) = synthetic_reversal()
    table["s"][:n1] = 2.0                  # sigma_bar 2, steady sigma^l 0.4
    m = reversal.measurements(table, settings=None)
    assert m["s_bar"] == pytest.approx(2.0)
    for name, ratio in (("1e-5", "s_l_ratio_1e-5"), ("early_min", "s_l_early_min_ratio"),
                        ("1e-4", "s_l_ratio_1e-4"), ("plateau", "s_l_plateau_ratio"),
                        ("peak", "s_l_peak_ratio"), ("max", "s_l_max_ratio")):
        assert m[f"s_l_{name}_over_s"] == pytest.approx(m[ratio] * 0.4 / 2.0), name
    s_l = 0.4 + 0.3 * bump
    assert m["s_l_max_over_s"] == pytest.approx(np.max(s_l) / 2.0)
    assert m["s_l_plateau_over_s"] == pytest.approx(
        np.mean(s_l[(post >= 3e-4) & (post <= 1e-2)]) / 2.0)


def test_estimates_are_mean_and_standard_error_over_realisations():
    tables = [synthetic_reversal(c)[0] for c in (0.5, 0.55, 0.65, 0.7)]
    est = reversal.measure.estimates(tables)
    assert est["contact_share"].mean == pytest.approx(0.6)
    assert est["contact_share"].se == pytest.approx(np.std([0.5, 0.55, 0.65, 0.7], ddof=1) / 2)
    assert est["contact_share"].n == 4 and not est["contact_share"].log
    # strains: geometric mean, SE in decades
    assert est["s_l_peak_strain"].log
    assert 10 ** est["s_l_peak_strain"].mean == pytest.approx(1e-3, rel=0.35)
    assert est["s_l_peak_strain"].se == 0.0


def test_shown_needs_the_papers_value_within_two_standard_errors_and_its_precision(monkeypatch):
    criteria = reversal.criteria
    contacts = (0.5, 0.55, 0.65, 0.7)                 # mean 0.6, SE 0.0456
    tables = [synthetic_reversal(c)[0] for c in contacts]
    mean, _ = analysis.average_tables(tables)
    se = np.std(contacts, ddof=1) / 2
    criterion = criteria.CRITERIA["steady_contact"]

    def row(paper_value, precision):
        paper = criteria.Paper(paper_value, precision)
        monkeypatch.setitem(criteria.CRITERIA, "steady_contact",
                            criterion._replace(paper=dict(contact_share=paper)))
        rows = criteria.figure1_shapes({0.001: mean}, None, {0.001: tables})
        return next(r for r in rows if r[0] == criterion.shape)

    # a paper value 1 SE off the measured mean is inside 2 SE, 3 SE off is not, when the
    # paper's own precision is tiny; a precision of 2 SE brings 3 SE back in
    assert row(0.6 + 1 * se, 1e-6)[-1]
    assert not row(0.6 + 3 * se, 1e-6)[-1]
    assert not row(0.6 - 3 * se, 1e-6)[-1]
    assert row(0.6 + 3 * se, 2 * se)[-1]
    shape, measured, paper, _ = row(0.65, 0.01)
    assert measured == f"0.6 ± {se:.2g}" and paper == "0.65 ± 0.01"
    # with the table's own reading (0.6 ± 0.1) the synthetic ensemble shows it
    monkeypatch.setitem(criteria.CRITERIA, "steady_contact", criterion)
    rows = criteria.figure1_shapes({0.001: mean}, None, {0.001: tables})
    assert dict((r[0], r[-1]) for r in rows)[criterion.shape]


def test_figure1_shapes_with_realisations_at_two_rates():
    tables = [synthetic_reversal(c)[0] for c in (0.55, 0.65)]
    mean, _ = analysis.average_tables(tables)
    rows = reversal.criteria.figure1_shapes({0.0005: mean, 0.001: mean}, None,
                                          {0.0005: tables, 0.001: tables})
    names = ["steady_contact", "steady_Zc", "steady_P", "steady_open_close", "rest_Zc",
             "rest_fabric", "reversal_resumes", "reversal_surge", "reversal_Zhmin",
             "reversal_P_l", "reversal_A_sign", "reversal_recovers", "reversal_minimum",
             "rate_collapse"]
    assert [r[0] for r in rows] == [reversal.CRITERIA[n].shape for n in names]
    shown_by = {n: r[-1] for n, r in zip(names, rows)}
    # the synthetic shapes sit at the paper's values (Z_c 1.5, sigma^l at 1e-4 steady, a
    # surge of 1.75 x at 1e-3, Z_hmin's minimum at 1e-2)
    assert all(shown_by[n] for n in ("steady_contact", "steady_Zc", "reversal_resumes",
                                     "reversal_surge", "reversal_Zhmin", "rate_collapse"))
    assert all(" ± " in r[1] for r in rows)
    assert rows[-1][1].startswith("max difference 0.00 ± 0")


def test_a_criterion_is_one_entry(monkeypatch):
    tables = [synthetic_reversal(c)[0] for c in (0.55, 0.65)]
    mean, _ = analysis.average_tables(tables)
    criteria = reversal.criteria
    monkeypatch.setitem(criteria.CRITERIA, "steady_repulsion", criteria.Criterion(
        "1", "steady: sigma^r below sigma^c", "7 Steady state: (a test's)",
        lambda c, x: (f"{x.m['rep_ratio']:.2f}", x.m["rep_ratio"] < c.limits["below"]),
        dict(below=1.0)))
    # a sweep's criterion whose cases are missing is left out
    monkeypatch.setitem(criteria.CRITERIA, "mu_none", criteria.Criterion(
        "2b", "never", "7 mu_p", lambda c, sw: None))
    rows = criteria.figure1_shapes({0.001: mean}, None, {0.001: tables})
    assert rows[-1] == ("steady: sigma^r below sigma^c", "0.50", "", True)
    ms = {k: dict(s_l_peak_strain=1e-3, s_l_peak=1.0, s_l_steady=1.0, s_bar=b, **{"s_l_at_1e-3": 1.0})
          for k, b in (("0", 1.0), ("1", 2.0))}
    assert [r[0] for r in criteria.sweep_shapes("2b", ms)] == \
        [criteria.CRITERIA[n].shape for n in ("mu_small_strain", "mu_large_strain")]


def test_peak_of_a_column_the_run_could_not_measure_is_nan():
    strain = np.array([1e-5, 1e-4, 1e-3])
    assert all(np.isnan(analysis.peak(strain, np.full(3, np.nan))))
    assert analysis.minimum(strain, np.array([np.nan, 2.0, 1.0])) == (1e-3, 1.0)


def test_first_crossing_interpolates():
    assert analysis.first_crossing([0.0, 1.0, 2.0], [-1.0, 1.0, -1.0]) == pytest.approx(0.5)
    assert analysis.first_crossing([0.0, 1.0], [1.0, 2.0], level=1.5) == pytest.approx(0.5)
    assert np.isnan(analysis.first_crossing([0.0, 1.0], [1.0, 2.0]))


def test_ratio_guards_a_zero_denominator():
    assert reversal.ratio(1.0, 4.0) == 0.25
    assert reversal.ratio(2.0, 0.0) == float("inf")
    assert np.isnan(reversal.ratio(0.0, 0.0))


# ---- sweeps, figures and the cost estimate

def test_sweep_cases_cover_the_papers_panels():
    for figure in ("2a", "2b", "2c", "3"):
        for scale in ("quick", "paper"):
            cases = reversal.sweep_cases(figure, scale)
            keys = [key for key, _, _, _ in cases]
            assert len(set(keys)) == len(keys) > 1
            assert all(name in PARAMETER_SETS for _, name, _, _ in cases)
    hmin = reversal.sweep_cases("2a", "quick")
    assert [label for _, _, label, _ in hmin] == ["1e-4", "3e-4", "1e-3", "3e-3", "1e-2"]
    # Fig. 3: the same set twice, the second with a rest of strain 0.01
    (k1, s1, _, c1), (k2, s2, _, c2) = reversal.sweep_cases("3", "quick")
    assert s1 == s2 and c1 == {} and c2 == {"rest_strain": 0.01}
    assert k2 == s2 + "_rest_strain0.01"


def read_parameter_sets():
    path = os.path.join(os.path.dirname(EXAMPLES), "potentials", "ness_sun.lubcontact")
    sets = {}
    with open(path) as f:
        for line in f:
            words = line.split("#")[0].split()
            if words:
                sets[words[0]] = [float(w) for w in words[1:]]
    return sets


PARAMETER_SETS = read_parameter_sets()


def test_sweep_parameter_sets_change_only_their_own_parameter():
    base = PARAMETER_SETS["base"]
    column = {"2a": 1, "2b": 5, "2c": 6}          # h_min, mu_p, k_rep
    for figure, k in column.items():
        for _, name, label, _ in reversal.sweep_cases(figure, "quick") + \
                reversal.sweep_cases(figure, "paper"):
            values = PARAMETER_SETS[name]
            assert values[k] == pytest.approx(float(label)), name
            assert [v for i, v in enumerate(values) if i != k] == \
                [v for i, v in enumerate(base) if i != k], name


def test_repulsion_scales_with_the_rate_between_the_scales():
    # the same sigma_r/sigma_c needs k_rep proportional to the shear rate
    quick = [float(label) for _, _, label, _ in reversal.sweep_cases("2c", "quick")][1:]
    paper = [float(label) for _, _, label, _ in reversal.sweep_cases("2c", "paper")][1:]
    rate_ratio = max(reversal.SCALES["quick"]["rates"]) / max(reversal.SCALES["paper"]["rates"])
    for q, p in zip(quick, paper):
        assert 0.3 * rate_ratio <= q / p <= 3 * rate_ratio


def small_settings():
    """The quick scale, smaller, with a uniform rate after reversal."""
    return dict(reversal.SCALES["quick"], rates=(0.01, 0.005), dt=0.001, npoints=4,
                pre_strain=0.3, rest_strain=0.05, post_strain=0.3, realisations=3, ramp=False)


def test_protocol_steps_as_the_deck_rounds_them():
    # gdot dt = 1e-5: pre 4 x 7500, rest 4 x 1250, log part to strain 0.1: 10000, then 4 x 5000
    assert reversal.protocol_steps(small_settings(), 0.01) == 30000 + 5000 + 10000 + 20000
    # half the rate, twice the steps
    assert reversal.protocol_steps(small_settings(), 0.005) == 2 * 65000


def test_protocol_steps_with_the_rate_ramp():
    # one log interval per decade, ramp to strain 1e-2 from a floor of 1e-3: the
    # intervals from 0, 1e-5, 1e-4, 1e-3 and 1e-2 run at 1e-3, 1e-3, 1e-2, 0.1 and 1 x gdot
    settings = dict(small_settings(), per_decade=1, ramp=True, ramp_strain=0.01, ramp_floor=0.001)
    assert [reversal.reversed_rate(settings, s) for s in (0.0, 1e-5, 1e-4, 1e-3, 1e-2, 0.05)] == \
        pytest.approx([1e-3, 1e-3, 1e-2, 0.1, 1.0, 1.0])
    log_part = 1000 + 4 * 9000
    assert reversal.protocol_steps(settings, 0.01) == 30000 + 5000 + log_part + 20000
    # a uniform rate a tenth as high: ten times the steps after reversal
    uniform = dict(small_settings(), per_decade=1, post_rate=0.1)
    assert reversal.protocol_steps(uniform, 0.01) == 30000 + 5000 + 10 * (10000 + 20000)


def test_core_hours_from_a_cost_per_step():
    # (65000 + 130000) steps x 3 realisations x 0.012 s = 7020 s = 1.95 h
    assert reversal.core_hours(small_settings(), 0.012) == pytest.approx(1.95)
    assert reversal.core_hours(small_settings(), 0.012, realisations=1) == pytest.approx(0.65)


def test_loop_time_reads_the_last_run():
    log = ("Loop time of 26.5 on 1 procs for 20000 steps with 5000 atoms\n"
           "...\nLoop time of 3.16273 on 2 procs for 500 steps with 4999 atoms\n")
    assert reversal.loop_time(log) == (3.16273, 2, 500, 4999)
    with pytest.raises(ValueError, match="Loop time"):
        reversal.loop_time("no runs here")


def test_cost_text_states_the_measurement():
    cost = dict(N=5000, procs=1, steps=500, seconds=3.0, seconds_per_step=0.006, gdot=0.001,
                steps_per_realisation={"0.001": 12000000}, realisations=20, core_hours=400.0,
                date="2026-01-01 00:00")
    text = reversal.cost_text(cost)
    for words in ("500 steps", "N = 5000", "3.00 s", "6.00 ms per step", "1.2e+07 steps at gdot 0.001", "400 core-hours"):
        assert words in text


def two_sources():
    """Two synthetic cases: b has twice a's stress; each has steady s over its pre-shear."""
    a = synthetic_table()
    b = dict(a, s=2.0 * a["s"])
    settings = dict(pre_strain=2.0, rest_strain=1.0)
    return {"a": dict(table=a, settings=settings, label="case a"),
            "b": dict(table=b, settings=settings, label="case b")}


def test_line_data_expands_each_and_scales():
    sources = two_sources()
    lines = reversal.line_data(sources, ["a", "b"], "rev", ("each", "s", "s", "sigma {name}", "-"))
    assert [label for label, _, _ in lines] == ["sigma case a", "sigma case b"]
    # scaled by its own steady value (4.0 and 8.0): the same curve twice
    np.testing.assert_allclose(lines[0][2], np.array([1.0, 4.0, 2.0, 0.5, 3.0]) / 4.0)
    np.testing.assert_allclose(lines[1][2], lines[0][2])
    np.testing.assert_allclose(lines[0][1], [1e-4, 1e-3, 1e-2, 1e-1, 1.0])
    # scaled by another source's steady value, on the paper's time axis
    (label, t, y), = reversal.line_data(sources, ["a", "b"], "t", ("b", "s", ("a", "s"), "x", "-"))
    np.testing.assert_allclose(y, sources["b"]["table"]["s"] / 4.0)
    np.testing.assert_allclose(t[:6], [-2.5, -2.0, -1.5, -1.0, -0.5, 0.0])
    # unscaled
    (_, _, y), = reversal.line_data(sources, [], "t", ("a", "s", None, "raw", "-"))
    np.testing.assert_array_equal(y, sources["a"]["table"]["s"])


def test_draw_writes_every_panel_of_a_table(tmp_path):
    sources = two_sources()
    centres = np.linspace(0.0, 0.05, 5)
    sources["a"]["pdf"] = {"steady": (centres, np.ones(5)), "rest": (centres, 2 * np.ones(5))}
    panels = [("p1.png", [dict(x="t", lines=[("each", "s", "s", "{name}", "-")]),
                          dict(x="rev", lines=[("a", "s", None, "a", "-")],
                               twin=[("b", "s", None, "b", "--")])]),
              ("p2.png", [dict(kind="pdf", src="a")])]
    paths = reversal.draw(panels, sources, ["a", "b"], str(tmp_path))
    assert [os.path.basename(p) for p in paths] == ["p1.png", "p2.png"]
    for p in paths:
        assert open(p, "rb").read(8) == b"\x89PNG\r\n\x1a\n"


def test_every_figure_table_names_columns_the_deck_writes():
    header = open(os.path.join(EXAMPLES, "reversal", "in.reversal")).read()
    columns = header.split('print "# phase strain ')[1].split('"')[0].split() + ["phase", "strain"]
    keys = [key for key, _, _, _ in reversal.sweep_cases("3", "quick")]
    panels = reversal.FIG1_PANELS + reversal.fig3_panels(keys) + reversal.sweep_panels("2a", ["x"])
    for _, axes in panels:
        for spec in axes:
            for src, column, norm, _, _ in spec.get("lines", []) + spec.get("twin", []):
                assert column in columns
                if norm is not None:
                    assert (norm[1] if isinstance(norm, tuple) else norm) in columns


def shape_measurements(**by_label):
    """Measurements with only what sweep_shapes reads; values (peak strain, peak ratio,
    steady sigma, sigma^l at 1e-3, rep ratio, h steady, h end of rest)."""
    out = {}
    for label, (ps, pr, sbar, sl3, rep, hs, hr) in by_label.items():
        out[label] = dict(s_l_peak_strain=ps, s_l_peak=pr, s_l_steady=1.0, s_bar=sbar,
                          **{"s_l_at_1e-3": sl3}, rep_ratio=rep, h_steady=hs, h_end_rest=hr)
    return out


def shown(shapes):
    return [row[-1] for row in shapes]


def test_sweep_shapes_hmin():
    ms = shape_measurements(**{"1e-2": (1e-2, 1.2, 1, 1, 0, 1, 1), "3e-3": (4e-3, 1.4, 1, 1, 0, 1, 1),
                               "1e-3": (1e-3, 1.6, 1, 1, 0, 1, 1), "3e-4": (6e-4, 1.7, 1, 1, 0, 1, 1),
                               "1e-4": (5e-4, 1.8, 1, 1, 0, 1, 1)})
    assert shown(reversal.sweep_shapes("2a", ms)) == [True, True, True]
    ms["3e-3"]["s_l_surge"] = False
    assert shown(reversal.sweep_shapes("2a", ms)) == [False, False, False]
    ms["3e-3"]["s_l_surge"] = True
    ms["1e-3"]["s_l_peak_strain"] = 2e-2          # peak strain no longer falls
    ms["1e-3"]["s_l_peak"] = 1.0                  # nor grows
    ms["1e-4"]["s_l_peak_strain"] = 5e-5          # and moves on below 3e-4 (no saturation)
    assert shown(reversal.sweep_shapes("2a", ms)) == [False, False, False]


def test_sweep_shapes_mu():
    ms = shape_measurements(**{"0": (0, 0, 1.0, 0.50, 0, 1, 1), "0.2": (0, 0, 1.5, 0.55, 0, 1, 1),
                               "1": (0, 0, 3.0, 0.52, 0, 1, 1)})
    assert shown(reversal.sweep_shapes("2b", ms)) == [True, True]
    ms["1"]["s_l_at_1e-3"] = 2.0                  # small strains now depend on mu_p
    ms["1"]["s_bar"] = 1.2                        # and steady stress hardly grows
    assert shown(reversal.sweep_shapes("2b", ms)) == [False, False]


def test_sweep_shapes_repulsion():
    ms = shape_measurements(**{"0": (1e-3, 1.5, 1.0, 1, float("nan"), 1, 1),
                               "1e-7": (1e-3, 1.3, 0.9, 1, 0.01, 1, 1),
                               "1e-5": (1e-3, 1.0, 0.5, 1, 1.0, 1, 1)})
    assert shown(reversal.sweep_shapes("2c", ms)) == [True, True, True]
    ms["1e-5"].update(s_bar=1.1, rep_ratio=0.05, s_l_peak=1.6)
    assert shown(reversal.sweep_shapes("2c", ms)) == [False, False, False]


def test_sweep_shapes_fig3():
    ms = shape_measurements(**{"full rest": (1e-3, 1.0, 1, 1, 1, 0.06, 0.08),
                               "rest 0.01": (1e-3, 2.0, 1, 1, 1, 0.06, 0.06)})
    assert shown(reversal.sweep_shapes("3", ms)) == [True, True, True]
    ms["rest 0.01"]["s_l_surge"] = False          # its maximum is the tail of an earlier decay
    assert shown(reversal.sweep_shapes("3", ms)) == [True, True, False]
    ms["full rest"].update(h_end_rest=0.06, s_l_peak=2.5)
    assert shown(reversal.sweep_shapes("3", ms)) == [False, False, False]
    assert reversal.sweep_shapes("3", {}) == []


def test_sweep_shapes_fig3_tolerance_from_the_realisations():
    # the paper's 'about +100 %' is 2.0 ± 0.25: a peak of 2.6 x steady is shown only when
    # its standard error brings 2.0 within 2 SE + 0.25
    ms = shape_measurements(**{"full rest": (1e-3, 1.0, 1, 1, 1, 0.06, 0.08),
                               "rest 0.01": (1e-3, 2.6, 1, 1, 1, 0.06, 0.06)})
    Estimate = reversal.Estimate

    def est(se):
        return {"rest 0.01": {"s_l_peak_ratio": Estimate(2.6, se, 4)},
                "full rest": {"s_l_peak_ratio": Estimate(1.0, 0.05, 4)}}

    assert shown(reversal.sweep_shapes("3", ms)) == [True, True, False]
    assert shown(reversal.sweep_shapes("3", ms, est(0.1))) == [True, True, False]
    rows = reversal.sweep_shapes("3", ms, est(0.2))
    assert shown(rows) == [True, True, True]
    assert rows[2][1] == "2.6 ± 0.2" and rows[2][2] == "2 ± 0.25"
    assert rows[1][1] == "peak/steady 1.00 ± 0.05"


def test_sweep_report_tabulates_every_case(tmp_path, monkeypatch):
    table = synthetic_table()
    monkeypatch.setattr(reversal.measure, "measurements", lambda mean, settings, rate=None: dict(
        s_bar=2.0, contact_share=0.6, rep_ratio=0.25, s_l_steady=1.0, **{"s_l_at_1e-4": 1.1},
        s_l_peak=1.5, s_l_peak_strain=1e-3, Zhmin_min=1.2, Zhmin_min_strain=1e-2, h_steady=0.006,
        h_end_rest=0.008, s_end_share=0.9, **{"s_l_at_1e-3": 1.4}))
    cases = [dict(key="rep_1e-5", set="rep_1e-5", label="full rest", rate=0.02, settings={}),
             dict(key="rep_1e-5_rest_strain0.01", set="rep_1e-5", label="rest 0.01", rate=0.02,
                  settings={}, changes={"rest_strain": 0.01})]
    path = reversal.sweep_report("3", cases, {c["key"]: table for c in cases},
                                 reversal.SCALES["quick"], "quick", str(tmp_path), ["x/fig3.png"], 12.0,
                                 realisations={c["key"]: [table, table] for c in cases})
    text = open(path).read()
    assert "| 1.5 ± 0 | 2 ± 0.25 | no |" in text        # short rest: the realisations' peak
    assert os.path.basename(path) == "report_fig3.md"
    assert "| full rest | `rep_1e-5` | 2 | 0.60 | 0.25 | 1.10 | 1.50 (0.001) |" in text
    assert text.count("| rest 0.01 | `rep_1e-5`, rest_strain 0.01 |") == 1
    assert "large k, rest 0.01: the sigma^l surge comes back" in text
    assert "`fig3.png`" in text


def test_cli_help_names_every_figure(capsys):
    with pytest.raises(SystemExit):
        reversal.main(["--help"])
    out = capsys.readouterr().out
    for word in ("--figure", "2a", "2b", "2c", "--sweep", "hmin", "repulsion", "--cost"):
        assert word in out


def test_cli_subcommands_run_the_studies(capsys, tmp_path):
    from test_convergence import write_ensemble
    with pytest.raises(SystemExit):
        reversal.main(["--help"])
    out = capsys.readouterr().out
    assert "SUBCOMMAND [its options]" in out.split("\n\n")[0]
    for name in ("fidelity", "convergence", "compare", "drag-check", "phi-scan"):
        assert f"\n    {name} " in out, name
        with pytest.raises(SystemExit) as done:
            reversal.main([name, "--help"])
        assert done.value.code == 0
        assert f" {name} [-h]" in capsys.readouterr().out.split("\n")[0], name
    # a subcommand runs its module: the convergence table of two ensembles
    a, b = write_ensemble(tmp_path / "a", transient=1.0), write_ensemble(tmp_path / "b")
    assert reversal.main(["convergence", "--out", str(tmp_path / "conv"), "--case",
                          f"St 1e-2={a}", "--limit", f"limit={b}"]) == 0
    assert "Stokes-number convergence" in (tmp_path / "conv.md").read_text()
    # after the driver's options it is refused, not taken for one
    with pytest.raises(SystemExit) as done:
        reversal.main(["--scale", "quick", "compare"])
    assert done.value.code == 2
    assert "the subcommand comes first" in capsys.readouterr().err
    # the modules run on their own as before
    for module in ("lubcontact.reversal.fidelity", "lubcontact.reversal.convergence",
                   "lubcontact.compare", "lubcontact.drag_check", "lubcontact.reversal.phi_scan"):
        usage = subprocess.run([sys.executable, "-m", module, "--help"], check=True,
                               capture_output=True, text=True).stdout.split("\n")[0]
        assert usage.startswith(f"usage: python3 -m {module} "), usage


def launcher():
    return reversal.launcher()


def test_tiny_protocol_run_goes_through_every_phase(tmp_path):
    out = tmp_path / "r.dat"
    args = [launcher(), "-in", "in.reversal", "-log", "none", "-screen", "none",
            "-var", "N", "120", "-var", "pre_strain", "0.3", "-var", "rest_strain", "0.05",
            "-var", "post_strain", "0.3", "-var", "npoints", "4", "-var", "per_decade", "2",
            "-var", "gdot", "0.01", "-var", "out", str(out),
            "-var", "pdf_prefix", str(tmp_path / "pdf"),
            "-var", "images", "yes", "-var", "image_prefix", str(tmp_path / "img")]
    subprocess.run(args, cwd=os.path.join(EXAMPLES, "reversal"), env=subprocess_env(), check=True)
    table = analysis.read_table(str(out))
    phase = table["phase"]
    assert set(phase) == {1.0, 2.0, 3.0}
    # raw xy stress = s * sign of the shear direction: positive before, negative well after reversal
    raw = table["s"] * np.where(phase == 3, -1.0, 1.0)
    assert raw[phase == 1][-1] > 0
    assert raw[phase == 3][-1] < 0
    # contacts open during the rest
    assert table["Zc"][phase == 2][-1] < 0.5 * table["Zc"][phase == 1][-1]
    # log-spaced points right after reversal
    assert table["strain"][phase == 3][0] == pytest.approx(1e-5, rel=0.01)
    for label in ("steady", "rest", "reversed"):
        centres, pdf = analysis.pdf_table(str(tmp_path / f"pdf_{label}.dat"))
        assert len(centres) == 52
        assert np.sum(pdf) * (centres[1] - centres[0]) == pytest.approx(1.0, rel=1e-6)
        # the dump-image snapshot of the same moment
        assert (tmp_path / f"img_{label}.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_pair_options_reach_the_pair_style(tmp_path):
    # the deck's pair_options variable runs the model's alternatives
    log = tmp_path / "log.lammps"
    args = [launcher(), "-in", "in.reversal", "-log", str(log), "-screen", "none",
            "-var", "N", "100", "-var", "pre_strain", "0.02", "-var", "rest_strain", "0.01",
            "-var", "post_strain", "0.2", "-var", "npoints", "2", "-var", "per_decade", "1",
            "-var", "out", str(tmp_path / "r.dat"), "-var", "pdf_prefix", str(tmp_path / "pdf"),
            "-var", "pair_options", "series jeffrey/onishi shear_velocity centre"]
    subprocess.run(args, cwd=os.path.join(EXAMPLES, "reversal"), env=subprocess_env(), check=True)
    lines = [line.split() for line in log.read_text().splitlines()]
    assert ["pair_style", "lubcontact", "series", "jeffrey/onishi", "shear_velocity",
            "centre"] in lines


def test_spin_column_and_the_legacy_spin_offset(tmp_path):
    # in steady shear the spheres turn with the flow (spin about 1); with
    # lubricate/poly's offset they spin up towards L_y times the flow's spin
    steady = {}
    for options in ("", "legacy_spin_offset yes"):
        out = tmp_path / f"r{len(options)}.dat"
        args = [launcher(), "-in", "in.reversal", "-log", "none", "-screen", "none",
                "-var", "N", "100", "-var", "pre_strain", "0.3", "-var", "rest_strain", "0.05",
                "-var", "post_strain", "0.2", "-var", "npoints", "3", "-var", "per_decade", "1",
                "-var", "gdot", "0.01", "-var", "out", str(out),
                "-var", "pdf_prefix", str(tmp_path / "pdf"), "-var", "pair_options", options]
        subprocess.run(args, cwd=os.path.join(EXAMPLES, "reversal"), env=subprocess_env(),
                       check=True)
        table = analysis.read_table(str(out))
        steady[options] = table["spin"][table["phase"] == 1][-1]
    assert 0.5 < steady[""] < 1.5
    assert steady["legacy_spin_offset yes"] > 2.5


def test_ramped_protocol_follows_the_strain_and_the_step_estimate(tmp_path):
    """With ramp yes the deck's rate after reversal is clamp(s/ramp_strain, floor, 1)
    of the interval's starting strain, and it runs the steps protocol_steps() says."""
    settings = dict(small_settings(), N=120, per_decade=2, ramp=True, ramp_strain=0.01,
                    ramp_floor=0.01, ramp_stiffness=True, realisations=1)
    out = tmp_path / "r.dat"
    log = tmp_path / "log"
    args = [launcher(), "-in", "in.reversal", "-log", str(log), "-screen", "none",
            "-var", "gdot", "0.01", "-var", "out", str(out), "-var", "pdf_prefix", str(tmp_path / "pdf")]
    for key in ("N", "pre_strain", "rest_strain", "post_strain", "npoints", "per_decade",
                "ramp_strain", "ramp_floor", "post_rate"):
        args += ["-var", key, str(settings[key])]
    args += ["-var", "ramp", "yes", "-var", "ramp_stiffness", "yes"]
    subprocess.run(args, cwd=os.path.join(EXAMPLES, "reversal"), env=subprocess_env(), check=True)
    table = analysis.read_table(str(out))
    rev = table["phase"] == 3
    assert np.all(table["rate"][~rev] == 1.0)
    strain = table["strain"][rev]
    starts = np.concatenate([[0.0], strain[:-1]])
    expected = [reversal.reversed_rate(settings, s) for s in starts]
    np.testing.assert_allclose(table["rate"][rev], expected, rtol=1e-4)
    assert table["rate"][rev][0] == 0.01 and table["rate"][rev][-1] == 1.0
    # every run's steps, less those of the packing (in.packing's own runs)
    steps = sum(int(n) for n in re.findall(r"for (\d+) steps with", log.read_text()))
    with open(os.path.join(EXAMPLES, "packing", "in.packing")) as f:
        packing = sum(int(n) for n in re.findall(r"^run\s+(\d+)", f.read(), re.M))
    assert steps - packing == reversal.protocol_steps(settings, 0.01)


def test_run_cases_reuse_reads_earlier_output(tmp_path):
    cases = []
    for key, value in (("a", 1.0), ("b", 2.0)):
        d = tmp_path / key
        d.mkdir()
        for seed in (1, 2):
            (d / f"r{seed}.dat").write_text(f"# phase strain s\n1 0.5 {value * seed}\n")
        cases.append(dict(key=key, dir=str(d), settings={}, rate=0.01))
    tables = reversal.run_cases(cases, realisations=2, jobs=1, reuse=True)
    assert sorted(tables) == ["a", "b"]
    assert [t["s"][0] for t in tables["b"]] == [2.0, 4.0]
    assert reversal.wall_text(None).startswith("Wall time of the runs: not measured")
    assert reversal.wall_text(12.4) == "Wall time of the runs started by this invocation: 12 s."


def test_no_run_refuses_an_unfinished_realisation(tmp_path):
    out = tmp_path / "out"
    d = out / "gdot_0.01"
    d.mkdir(parents=True)
    for seed, end in ((1, "reversal: done, output in r1.dat\n"), (2, "Step Temp\n100 0.1\n")):
        (d / f"r{seed}.dat").write_text("# phase strain s\n1 0.5 1.0\n")
        (d / f"log.r{seed}").write_text("LAMMPS\n" + end)      # r2: cut short, no end line
    case = dict(key="k", dir=str(d), settings={}, rate=0.01)
    with pytest.raises(SystemExit, match="did not finish") as refused:
        reversal.run_cases([case], realisations=2, jobs=1, reuse=True)
    assert str(d / "log.r2") in str(refused.value) and "log.r1" not in str(refused.value)
    with pytest.raises(SystemExit, match="r3.dat \\(missing\\)"):
        reversal.run_cases([case], realisations=3, jobs=1, reuse=True)
    # the driver stops with the message before reporting anything
    with pytest.raises(SystemExit, match="log.r2 \\(no 'reversal: done'\\); run them with --resume"):
        reversal.main(["--no-run", "--realisations", "2", "--override", "rates", "0.01",
                       "--out", str(out)])
    assert not (out / "report.md").exists()
    (d / "log.r2").write_text("reversal: done\n")
    assert len(reversal.run_cases([case], realisations=2, jobs=1, reuse=True)["k"]) == 2


def test_resume_runs_only_what_did_not_finish(tmp_path, monkeypatch):
    d = tmp_path / "case"
    d.mkdir()
    (d / "r1.dat").write_text("# phase strain s\n1 0.5 1.0\n")
    (d / "log.r1").write_text("...\nreversal: done, output in r1.dat\n")
    (d / "r2.dat").write_text("# phase strain s\n1 0.5 9.0\n")       # cut short: no 'done'
    (d / "log.r2").write_text("ERROR: ...\n")
    assert reversal.finished(str(d), 1) and not reversal.finished(str(d), 2)
    assert not reversal.finished(str(d), 3)
    ran = []

    def fake_run_one(settings, rate, seed, outdir, extra=(), image_prefix=None):
        ran.append(seed)
        out = os.path.join(outdir, f"r{seed}.dat")
        with open(out, "w") as f:
            f.write(f"# phase strain s\n1 0.5 {seed}.0\n")
        return seed, out, 0.0

    monkeypatch.setattr(reversal.runner, "run_one", fake_run_one)
    case = dict(key="k", dir=str(d), settings={}, rate=0.01)
    tables = reversal.run_cases([case], realisations=3, jobs=1, resume=True)
    assert sorted(ran) == [2, 3]
    assert sorted(t["s"][0] for t in tables["k"]) == [1.0, 2.0, 3.0]


def fake_realisations(monkeypatch):
    """runner.run_one replaced by a synthetic realisation with every deck column;
    returns the list of (case folder, seed) it ran."""
    from test_convergence import deck_columns
    ran = []

    def run_one(settings, rate, seed, outdir, extra=(), image_prefix=None):
        ran.append((os.path.relpath(outdir, os.path.dirname(os.path.dirname(outdir))), seed))
        table = synthetic_reversal(0.5 + 0.05 * seed)[0]
        out = os.path.join(outdir, f"r{seed}.dat")
        n = len(table["strain"])
        np.savetxt(out, np.column_stack([table.get(c, np.ones(n)) for c in deck_columns()]),
                   header=" ".join(deck_columns()))
        with open(os.path.join(outdir, f"log.r{seed}"), "w") as f:
            f.write("reversal: done\n")
        return seed, out, 0.0

    monkeypatch.setattr(reversal.runner, "run_one", run_one)
    return ran


def test_sweeps_copy_the_realisations_they_share(tmp_path, monkeypatch):
    ran = fake_realisations(monkeypatch)
    out = str(tmp_path / "out")
    words = ["--out", out, "--realisations", "2", "--jobs", "1"]
    reversal.main(["--figure", "2b"] + words)
    assert ("fig2b/base", 1) in ran and len(ran) == 10
    # 2c's base (k 0) is 2b's base: the same deck words, so copied; its other cases run
    del ran[:]
    reversal.main(["--figure", "2c", "--resume"] + words)
    assert sorted(ran) == [(f"fig2c/{k}", s) for k in ("rep_1e-6", "rep_1e-7", "rep_1e-8")
                           for s in (1, 2)]
    for name in ("r1.dat", "log.r1", "words.r1.json"):
        assert (tmp_path / "out/fig2c/base" / name).read_bytes() == \
            (tmp_path / "out/fig2b/base" / name).read_bytes()
    # Fig. 3's full rest is 2c's rep_1e-6; its short rest differs in rest_strain
    del ran[:]
    reversal.main(["--figure", "3", "--resume"] + words)
    assert sorted(ran) == [("fig3/rep_1e-6_rest_strain0.01", 1), ("fig3/rep_1e-6_rest_strain0.01", 2)]
    # without --resume, another invocation runs its own (a rebuilt package may differ) ...
    del ran[:]
    reversal.main(["--figure", "2c"] + words)
    assert len(ran) == 8
    # ... but one invocation shares among its figures: 2b's base is then 2c's
    del ran[:]
    settings = dict(reversal.SCALES["quick"], realisations=2)
    since = reversal.runner.time.time()
    for figure in ("2b", "2c"):
        reversal.run_sweep(figure, settings, "quick", out, 1, [], since=since)
    assert len(ran) == 10 + 6 and ("fig2c/base", 1) not in ran
    # and Fig. 1's fastest rate is the sweeps' base (realisation 1 renders the snapshots)
    fig1 = reversal.cli.figure1_cases(settings, out, [])[-1]
    base = next(c for c in reversal.cli.sweep_run_cases("2b", settings, "quick", out, [])
                if c["set"] == "base")
    assert reversal.runner.case_identity(fig1, 2) == reversal.runner.case_identity(base, 2)


def test_identity_is_what_lammps_runs():
    # LAMMPS keeps the first -var of a name; the output paths and pictures do not count
    assert reversal.runner.identity(["-var", "set", "mu_1", "-var", "out", "a.dat",
                                     "-var", "set", "base", "-var", "images", "yes"]) == \
        dict(variables={"set": "mu_1"}, others=[])


def test_driver_overrides_scale_settings_and_passes_the_rest_to_the_deck():
    settings = dict(reversal.SCALES["quick"])
    extra = reversal.apply_overrides(settings, [("rates", "0.001,0.0005"), ("N", "600"),
                                                ("set", "mu_0.5")])
    assert settings["rates"] == (0.001, 0.0005) and settings["N"] == 600
    assert extra == ["-var", "set", "mu_0.5"]


def test_relative_out_is_taken_from_where_the_driver_was_started(tmp_path, monkeypatch):
    # the runs start in the deck's folder, so a relative --out must be resolved first
    seen = {}

    def fake_figure1(settings, scale, out, *args, **kwargs):
        seen["out"] = out
        report = os.path.join(out, "report.md")
        os.makedirs(out, exist_ok=True)
        with open(report, "w") as f:
            f.write("report\n")
        return report

    monkeypatch.setattr(reversal.cli, "run_figure1", fake_figure1)
    monkeypatch.chdir(tmp_path)
    reversal.main(["--out", "results/here"])
    assert seen["out"] == os.path.join(str(tmp_path), "results", "here")


def tiny_reversal(tmp_path, name, *words, check=True, post_strain="0.12"):
    """in.reversal on 100 spheres with a short protocol (gdot dt 1e-5: 10000 steps to
    strain 0.1 after reversal); returns (output file, log file, completed process).
    (A -var in words does not replace one of these: the first definition holds.)"""
    out, log = tmp_path / f"{name}.dat", tmp_path / f"log.{name}"
    args = [launcher(), "-in", "in.reversal", "-log", str(log), "-screen", "none",
            "-var", "N", "100", "-var", "pre_strain", "0.03", "-var", "rest_strain", "0.01",
            "-var", "post_strain", post_strain, "-var", "npoints", "3", "-var", "per_decade", "3",
            "-var", "gdot", "0.01", "-var", "out", str(out),
            "-var", "pdf_prefix", str(tmp_path / f"pdf_{name}")] + list(words)
    done = subprocess.run(args, cwd=os.path.join(EXAMPLES, "reversal"), env=subprocess_env(),
                          check=check)
    return out, log, done


def test_sampling_print_writes_the_points_of_sampling_runs(tmp_path):
    runs, _, _ = tiny_reversal(tmp_path, "runs")
    printed, log, _ = tiny_reversal(tmp_path, "print", "-var", "sampling", "print")
    a, b = analysis.read_table(str(runs)), analysis.read_table(str(printed))
    assert list(a) == list(b)
    np.testing.assert_array_equal(a["phase"], b["phase"])
    np.testing.assert_array_equal(a["strain"], b["strain"])
    rev = b["phase"] == 3
    assert b["strain"][rev][0] == pytest.approx(1e-5) and np.sum(b["strain"][rev] <= 0.1) == 13
    for name, column in b.items():
        assert np.all(np.isfinite(column)), name
    # before reversal the two are the same run
    before = b["phase"] < 3
    np.testing.assert_array_equal(a["s"][before], b["s"][before])
    # the log-spaced part is one run of 10000 steps, then the snapshot's run 0
    after = log.read_text().split("variable        phase equal 3")[1]
    assert re.findall(r"for (\d+) steps with", after)[:2] == ["10000", "0"]
    assert (tmp_path / "pdf_print_reversed.dat").exists()


def test_sampling_print_refuses_a_varying_rate(tmp_path):
    for words in (("-var", "ramp", "yes"), ("-var", "post_rate", "0.5")):
        _, log, done = tiny_reversal(tmp_path, "bad", "-var", "sampling", "print", *words,
                                     check=False)
        assert done.returncode != 0
        assert "sampling print needs a constant rate after reversal (ramp no, post_rate 1)" \
            in log.read_text()


def test_control_stress_holds_the_pre_shear_stress(tmp_path):
    rate, _, _ = tiny_reversal(tmp_path, "rate")
    stress, log, _ = tiny_reversal(tmp_path, "stress", "-var", "control", "stress",
                                   "-var", "stress_pre_strain", "0.03")
    a, b = analysis.read_table(str(rate)), analysis.read_table(str(stress))
    assert list(a) == list(b)
    for name, column in b.items():
        assert np.all(np.isfinite(column)), name
    # phase 1 runs at the rate first, as under rate control, then 3 more
    # points under stress control at its steady stress (the mean s of its
    # second half of points)
    na = int(np.sum(a["phase"] == 1))
    np.testing.assert_array_equal(a["s"][a["phase"] == 1], b["s"][b["phase"] == 1][:na])
    target = float(re.search(r"in.reversal: stress_target ([-+0-9.eE]+), the steady stress",
                             log.read_text()).group(1))
    s1 = a["s"][a["phase"] == 1]
    assert target == pytest.approx(np.mean(s1[len(s1) // 2:]), rel=1e-5)
    assert np.sum(b["phase"] == 1) == na + 3
    # phase 3: the strain reaches every target point, the rate is the fix's
    rev = b["phase"] == 3
    assert np.all(np.diff(b["strain"][rev]) >= 0) and b["strain"][rev][-1] >= 0.12
    assert np.all(b["rate"][rev] > 0) and not np.all(b["rate"][rev] == 1.0)
    assert "reversal: done" in log.read_text()


@pytest.mark.parametrize("post, log_points", [(0.003, 8), (1e-3, 7)])
def test_control_stress_stops_at_a_post_strain_below_0_1(tmp_path, post, log_points):
    # per_decade 3: log-spaced points 1e-5 10^(k/3) up to post_strain, then one at
    # post_strain unless it is one of them (1e-3 is), and none evenly spaced
    out, log, _ = tiny_reversal(tmp_path, "short", "-var", "control", "stress",
                                "-var", "stress_pre_strain", "0.03", post_strain=str(post))
    assert "reversal: done" in log.read_text()
    t = analysis.read_table(str(out))
    strain = t["strain"][t["phase"] == 3]
    targets = [1e-5 * 10 ** (k / 3) for k in range(log_points)]
    if targets[-1] < post * (1 - 1e-6):
        targets.append(post)
    assert len(strain) == len(targets)
    # each point at the first step past its target (a step is about 1e-5 of strain here)
    assert np.all(strain >= np.array(targets) * (1 - 1e-9))
    assert np.all(strain < np.array(targets) + 1e-4)
    assert np.all(np.diff(strain) > 0)
    # the _reversed snapshot, at the last point when post_strain is below 1e-2
    assert (tmp_path / "pdf_short_reversed.dat").exists()


def test_control_stress_refuses_what_it_cannot_do(tmp_path):
    cases = [(("-var", "stress_target", "-0.1"),
              "in.reversal: stress_target must be > 0 (the stress of the pre-shear, in its "
              "direction; phase 3 holds -stress_target), not -0.1"),
             (("-var", "ramp", "yes"), "in.reversal: control stress sets the rate itself"),
             (("-var", "sampling", "print"), "in.reversal: control stress needs sampling runs"),
             (("-var", "model", "stock"), "in.reversal: control stress needs model lubcontact")]
    for words, text in cases:
        _, log, done = tiny_reversal(tmp_path, "bad", "-var", "control", "stress", *words,
                                     check=False)
        assert done.returncode != 0
        assert text in log.read_text(), words
    _, log, done = tiny_reversal(tmp_path, "bad", "-var", "control", "strain", check=False)
    assert done.returncode != 0
    assert "in.reversal: control is strain; expected rate or stress" in log.read_text()


def test_stock_model_writes_the_columns_it_can_measure(tmp_path):
    stock, log, _ = tiny_reversal(tmp_path, "stock", "-var", "model", "stock")
    ours, _, _ = tiny_reversal(tmp_path, "ours")
    # the pair style as LAMMPS read it (the log's last echo is the substituted line)
    echoed = log.read_text().splitlines()
    style = [line.split() for line in echoed if line.startswith("pair_style      hybrid")][-1]
    assert style[2:9] == ["gran/hooke/history", "20000", "5714.285714", "0.0", "0.0", "0.2", "0"]
    assert style[9:13] == ["lubricate/poly", "0.1", "1", "0"] and style[15:] == ["1", "0"]
    # lubricate/poly's cut-offs: a_i + a_j + h_min and a_i + a_j + h_max, radii 0.6/1.4 and 0.6
    cuts = {}
    for line in echoed:
        words = line.split()
        if words[:1] == ["pair_coeff"] and words[3:4] == ["lubricate/poly"]:
            cuts[(words[1], words[2])] = words[4:]
    for (i, j), cut in cuts.items():
        assert "$" not in " ".join(cut)
        contact = sum({"1": 0.6 / 1.4, "2": 0.6}[t] for t in (i, j))
        np.testing.assert_allclose([float(c) for c in cut], [contact + 0.001, contact + 0.05])
    assert sorted(cuts) == [("1", "1"), ("1", "2"), ("2", "2")]
    table, reference = analysis.read_table(str(stock)), analysis.read_table(str(ours))
    assert list(table) == list(reference)
    np.testing.assert_array_equal(table["strain"], reference["strain"])
    measured = {"phase", "strain", "s", "s_l", "s_c", "s_r", "P", "P_l", "P_c", "P_r", "Zc",
                "rate", "spin", "s_d"}
    for name, column in table.items():
        assert np.all(np.isfinite(column) if name in measured else np.isnan(column)), name
    assert np.all(table["s_d"] == 0.0)    # no drag
    # the parts add up to the total, and the steady shear stress has our sign and size
    np.testing.assert_allclose(table["s_l"] + table["s_c"], table["s"], rtol=1e-4, atol=1e-9)
    np.testing.assert_allclose(table["P_l"] + table["P_c"], table["P"], rtol=1e-4, atol=1e-9)
    pre = table["phase"] == 1
    assert 0.5 < table["s"][pre][-1] / reference["s"][pre][-1] < 2.0
    assert table["Zc"][pre][-1] > 0
    # lubricate/poly's spin offset: spheres turn faster than the flow
    assert table["spin"][pre][-1] > 2.0
    assert not list(tmp_path.glob("pdf_stock_*"))
    # the driver's averaging and report cope with the nan columns
    case = tmp_path / "results" / "gdot_0.01"
    case.mkdir(parents=True)
    (case / "r1.dat").write_text(stock.read_text())
    reversal.main(["--no-run", "--realisations", "1", "--override", "rates", "0.01",
                   "--override", "model", "stock", "--out", str(tmp_path / "results")])
    text = (tmp_path / "results" / "report.md").read_text()
    assert "Model `stock`" in text and "nan" in text


def test_zc_p_counts_the_contacts_above_a_fraction_of_the_steady_pressure(tmp_path):
    # zc_fraction 0 counts every contact, as Zc; a fraction far above any contact's
    # share of the pressure counts none once the steady pressure is measured
    every, _, _ = tiny_reversal(tmp_path, "every", "-var", "zc_fraction", "0")
    none, _, _ = tiny_reversal(tmp_path, "none", "-var", "zc_fraction", "1e3")
    a, b = analysis.read_table(str(every)), analysis.read_table(str(none))
    np.testing.assert_array_equal(a["Zc_P"], a["Zc"])
    assert a["Zc"][0] > 0
    assert b["Zc_P"][0] == b["Zc"][0]          # the first point: no pressure measured yet
    assert np.all(b["Zc_P"][1:] == 0.0)
    np.testing.assert_array_equal(b["Zc"], a["Zc"])


def test_a_packing_written_to_a_path_is_read_back(tmp_path):
    # out_packing and data take paths (with / and .), which the if command's Boolean
    # cannot compare as words, and the written packing holds no pair coefficients, so
    # read_data before pair_style lubcontact reads it
    packing = tmp_path / "packings" / "p.data"
    packing.parent.mkdir()
    built, _, _ = tiny_reversal(tmp_path, "built", "-var", "out_packing", str(packing))
    assert "Pair Coeffs" not in packing.read_text()
    read, log, _ = tiny_reversal(tmp_path, "read", "-var", "data", str(packing))
    text = log.read_text()
    assert "reversal: done" in text and "read_data " + str(packing) in text
    assert "packing: N =" not in text                   # in.packing did not run
    a, b = analysis.read_table(str(built)), analysis.read_table(str(read))
    assert list(a) == list(b)
    np.testing.assert_array_equal(a["phase"], b["phase"])
    np.testing.assert_array_equal(a["strain"], b["strain"])
    # the same seed and N: the same spheres, so the same first point to rounding
    first = [a[name][0] for name in a], [b[name][0] for name in b]
    np.testing.assert_allclose(first[1], first[0], rtol=1e-6, atol=1e-12)


def test_stock_model_refuses_another_parameter_set(tmp_path):
    # a set name with a '.' (no word of the if command's Boolean parser) still
    # reaches the deck's own message
    _, log, done = tiny_reversal(tmp_path, "set", "-var", "model", "stock", "-var", "set",
                                 "mu_0.5", check=False)
    assert done.returncode != 0
    assert "model stock has the parameters of set base only, not set mu_0.5" in log.read_text()


def build_packing(tmp_path, *words, check=True):
    """in.packing on 100 spheres written to tmp_path/p.data; (its path, the log's text)."""
    packing, log = tmp_path / "p.data", tmp_path / "log.packing"
    args = [launcher(), "-in", "in.packing", "-log", str(log), "-screen", "none",
            "-var", "N", "100", "-var", "out_packing", str(packing)] + list(words)
    subprocess.run(args, cwd=os.path.join(EXAMPLES, "packing"), env=subprocess_env(),
                   check=check)
    return packing, log.read_text()


def packing_types_and_fraction(path):
    """({type: count}, solid fraction) of a data file written by in.packing."""
    lines = path.read_text().splitlines()
    lengths = [float(b) - float(a) for a, b, *_ in
               (l.split() for l in lines if l.split()[-1:] in (["xhi"], ["yhi"], ["zhi"]))]
    start = next(k for k, l in enumerate(lines) if l.startswith("Atoms")) + 2
    counts, volume = {}, 0.0
    for line in lines[start:]:
        if not line.strip():
            break
        words = line.split()     # atom_style sphere: id type diameter density x y z ...
        counts[int(words[1])] = counts.get(int(words[1]), 0) + 1
        volume += np.pi / 6 * float(words[2]) ** 3
    return counts, volume / np.prod(lengths)


@pytest.mark.parametrize("mixture, small", [("number", 50), ("volume", 73)])
def test_packing_mixture_by_number_or_by_volume(tmp_path, mixture, small):
    packing, _ = build_packing(tmp_path, "-var", "mixture", mixture)
    counts, phi = packing_types_and_fraction(packing)
    assert counts == {1: small, 2: 100 - small}
    assert phi == pytest.approx(0.54, rel=1e-6)


def test_packing_refuses_another_mixture(tmp_path):
    packing, log = build_packing(tmp_path, "-var", "mixture", "mass", check=False)
    assert "in.packing: mixture is mass; expected number or volume" in log
    assert not packing.exists()
